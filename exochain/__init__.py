"""exochain: dynamics and synchronization of human-plus-exoskeleton kinematic chains.

The public API is listed, with explicit imports and ``__all__``, in ``__init__.pyi``; each name
is imported on first use (`lazy_loader`), so ``import exochain`` and the command line start
without loading Pinocchio, matplotlib or meshcat until a name that needs them is touched.
"""

import lazy_loader

from exochain._version import __version__

__getattr__, __dir__, _names = lazy_loader.attach_stub(__name__, __file__)
__all__ = [*_names, "__version__"]

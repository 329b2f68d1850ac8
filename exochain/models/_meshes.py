"""Mesh files stay in their package: resolve and check every file a URDF's geometry names.

Pinocchio resolves ``package://../../..``, absolute paths and ``file://`` URIs to any file, and
the playback embeds a mesh's bytes (and a Collada mesh's texture images) into a page the user
shares. `resolve` runs on the URDF text before Pinocchio sees it, for every ``<mesh>`` of a
visual or a collision and every ``<texture>``:

- ``package://PKG/PATH`` is looked up in the package folders in order, as Pinocchio does; after
  resolving ``..`` and symlinks the file must lie inside the folder it was found in;
- ``file://PATH``, absolute and relative paths are taken in the model file's own folder and must
  lie inside it; a URDF string has no folder, so it may name none;
- the file must be a regular file (no fifo, device or folder) of at most 64 MB; a ``.dae``'s
  texture images (``<init_from>``, which the playback reads) must lie beside it the same way.

``trusted=True`` lifts the folder rules (files are found where Pinocchio finds them), not the
file checks. The result maps each filename to the checked absolute path; Pinocchio is given
those, so it loads exactly the files that were checked.
"""

from __future__ import annotations

import xml.etree.ElementTree as ET
from collections.abc import Sequence
from pathlib import Path, PurePosixPath

from exochain.errors import ModelError
from exochain.models._xml import TRUST_HINT, check_file, refuse_declarations


def resolve(
    root: ET.Element,
    *,
    label: str,
    folder: Path | None,
    package_dirs: Sequence[str],
    trusted: bool = False,
) -> dict[str, str]:
    """Check the files a URDF's geometry names; return filename -> checked absolute path.

    Args:
        root: The URDF's ``<robot>`` element.
        label: The model's name in messages.
        folder: The model file's folder (None for a URDF string).
        package_dirs: The folders searched for ``package://`` URIs, in order.
        trusted: Lift the folder rules.

    Raises:
        ModelError: A file outside its package or the model's folder, missing, not a regular
            file, or too large (naming the file).
    """
    resolved: dict[str, str] = {}
    for element in _file_elements(root):
        filename = element.get("filename")
        if not filename or filename in resolved:
            continue
        found = _locate(filename, label, folder, package_dirs, trusted)
        if found is None:  # trusted, and not where exochain looks: Pinocchio searches on
            continue
        path, base = found
        check_file(path, f"{label}: mesh file")
        if path.suffix.lower() == ".dae":
            _check_textures(path, base, label)
        resolved[filename] = str(path)
    return resolved


def with_paths(root: ET.Element, resolved: dict[str, str]) -> str:
    """Return the URDF text with each checked filename replaced by its absolute path."""
    copy = ET.fromstring(ET.tostring(root, encoding="unicode"))
    for element in _file_elements(copy):
        filename = element.get("filename")
        if filename in resolved:
            element.set("filename", resolved[filename])
    return ET.tostring(copy, encoding="unicode")


def _file_elements(root: ET.Element) -> list[ET.Element]:
    found = []
    for link in root.findall("link"):
        for kind in ("visual", "collision"):
            found += link.findall(f"{kind}/geometry/mesh")
        found += link.findall("visual/material/texture")
    found += root.findall("material/texture")
    return found


def _locate(
    filename: str, label: str, folder: Path | None, package_dirs: Sequence[str], trusted: bool
) -> tuple[Path, Path | None] | None:
    """The file a filename names and the folder it must lie in (None: trusted, anywhere)."""
    if filename.startswith("package://"):
        relative = PurePosixPath(filename.removeprefix("package://"))
        for directory in package_dirs:
            candidate = Path(directory) / relative
            if candidate.exists():
                return _inside(candidate, Path(directory), filename, label, trusted)
        if trusted:
            return None
        searched = ", ".join(package_dirs)
        raise ModelError(f"{label}: mesh {filename!r} not found in the package folders {searched}")
    path_text = filename.removeprefix("file://")
    if "://" in path_text:
        raise ModelError(
            f"{label}: mesh {filename!r}: accepted: package://, file:// or a path to a file"
        )
    path = Path(path_text)
    if trusted:
        if path.is_absolute() or folder is None:
            return (path, None) if path.exists() else None
        return (folder / path, None) if (folder / path).exists() else None
    if folder is None:
        raise ModelError(
            f"{label}: mesh {filename!r} names a local file, but a URDF string has no folder; "
            f"accepted: package:// URIs ({TRUST_HINT})"
        )
    return _inside(folder / path, folder, filename, label, trusted)


def _inside(
    candidate: Path, base: Path, filename: str, label: str, trusted: bool
) -> tuple[Path, Path | None]:
    path, folder = candidate.resolve(), base.resolve()
    if trusted:
        return path, None
    if not path.is_relative_to(folder):
        raise ModelError(
            f"{label}: mesh {filename!r} resolves to {str(path)!r}, outside {str(folder)!r}; "
            f"accepted: files inside the package or the model's folder ({TRUST_HINT})"
        )
    return path, folder


def _check_textures(dae: Path, base: Path | None, label: str) -> None:
    """A Collada mesh's images are read into the playback too: they follow the mesh's rules."""
    data = dae.read_bytes()
    refuse_declarations(data, str(dae))
    try:
        root = ET.fromstring(data)
    except ET.ParseError as exc:
        raise ModelError(f"{label}: mesh {str(dae)!r} is malformed Collada: {exc}") from None
    for element in root.iter():
        if not (isinstance(element.tag, str) and element.tag.endswith("init_from")):
            continue
        if not element.text or not element.text.strip():
            continue
        image = Path(element.text)
        path = (image if image.is_absolute() else dae.parent / image).resolve()
        if base is not None and not path.is_relative_to(base):
            raise ModelError(
                f"{label}: mesh {str(dae)!r} names the image {element.text!r} ({str(path)!r}) "
                f"outside {str(base)!r}; accepted: images beside the mesh ({TRUST_HINT})"
            )
        if path.exists():
            check_file(path, f"{label}: texture image")

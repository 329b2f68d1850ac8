"""Hostile model files shared by the safe-mode unit tests and the CLI corpus.

Each payload is real: run through xacro unchecked (``trusted=True``) it does what it says (the
unit tests in ``tests/models/test_xacro.py`` prove it in a scratch folder), so the safe mode's
refusal is the only thing between the file and the machine.
"""

from __future__ import annotations

HEAD = '<?xml version="1.0"?>\n<robot name="evil" xmlns:xacro="http://www.ros.org/wiki/xacro">\n'
TAIL = "</robot>\n"

# A valid one-joint body, so that a document gets as far as Pinocchio when nothing stops it.
BODY = """  <link name="world"/>
  <joint name="pivot" type="revolute">
    <parent link="world"/><child link="bob"/><axis xyz="0 -1 0"/>
    <limit lower="-6" upper="6" effort="100" velocity="100"/>
  </joint>
  <link name="bob">
    <inertial><origin xyz="0 0 -0.8"/><mass value="2.0"/>
      <inertia ixx="0" ixy="0" ixz="0" iyy="0" iyz="0" izz="0"/></inertial>
  </link>
"""


def xacro(body: str) -> str:
    """A xacro document around ``body``."""
    return HEAD + body + TAIL


def globals_of(function: str) -> str:
    """An expression for the module globals of a xacro function, without one ``__`` name.

    xacro refuses names starting with ``__``, not strings: ``vars(type(f))['__globals__']`` is
    the functions' ``__globals__`` descriptor, and the ``__get__`` slot of its own type applies
    it to ``f``.
    """
    descriptor = f"python.vars(python.type({function}))['__globals__']"
    return f"python.vars(python.type({descriptor}))['__get__']({descriptor}, {function})"


def system(command: str, via: str = "xacro.load_yaml") -> str:
    """A ``${...}`` expression that runs a shell command through ``via``'s globals (``os``)."""
    return f"{globals_of(via)}['os'].system('{command}')"


def touch(marker: str, via: str = "xacro.load_yaml") -> str:
    """A xacro document whose only link is named by a ``${...}`` that creates ``marker``."""
    return xacro(f'  <link name="${{{system(f"touch {marker}", via)}}}"/>\n')


def arg_splice(marker: str) -> str:
    """A ``$(arg)`` default that is Python code, spliced into ``${...}`` by xacro."""
    code = system(f"touch {marker}")
    arg = f'  <xacro:arg name="code" default="{code}"/>\n'
    return xacro(arg + '  <link name="${$(arg code)}"/>\n')


def eval_splice(marker: str) -> str:
    """A property holding code, spliced into ``$(eval ...)`` (whose names reach builtins)."""
    code = f"exec('import os; os.system(&quot;touch {marker}&quot;)', dict())"
    prop = f'  <xacro:property name="code" value="{code}"/>\n'
    return xacro(prop + '  <link name="$(eval ${code})"/>\n')


def macro_bomb(levels: int, fan: int = 4) -> str:
    """Macros calling the one below ``fan`` times: ``fan ** levels`` links."""
    lines = ['  <xacro:macro name="m0"><link name="x"/></xacro:macro>']
    for level in range(1, levels + 1):
        calls = f"<xacro:m{level - 1}/>" * fan
        lines.append(f'  <xacro:macro name="m{level}">{calls}</xacro:macro>')
    lines.append(f"  <xacro:m{levels}/>")
    return xacro("\n".join(lines) + "\n")


def block_bomb(levels: int, fan: int = 4) -> str:
    """Property blocks inserting the one below ``fan`` times: ``fan ** levels`` links."""
    lines = ['  <xacro:property name="b0"><link name="x"/></xacro:property>']
    for level in range(1, levels + 1):
        inserts = f'<xacro:insert_block name="b{level - 1}"/>' * fan
        lines.append(f'  <xacro:property name="b{level}">{inserts}</xacro:property>')
    lines.append(f'  <xacro:insert_block name="b{levels}"/>')
    return xacro("\n".join(lines) + "\n")


BILLION_LAUGHS = """<?xml version="1.0"?>
<!DOCTYPE robot [
  <!ENTITY a "aaaaaaaaaa">
  <!ENTITY b "&a;&a;&a;&a;&a;&a;&a;&a;&a;&a;">
  <!ENTITY c "&b;&b;&b;&b;&b;&b;&b;&b;&b;&b;">
  <!ENTITY d "&c;&c;&c;&c;&c;&c;&c;&c;&c;&c;">
  <!ENTITY e "&d;&d;&d;&d;&d;&d;&d;&d;&d;&d;">
  <!ENTITY f "&e;&e;&e;&e;&e;&e;&e;&e;&e;&e;">
  <!ENTITY g "&f;&f;&f;&f;&f;&f;&f;&f;&f;&f;">
]>
<robot name="&g;"><link name="world"/></robot>
"""

URDF = """<?xml version="1.0"?>
<robot name="evil">
  <link name="frame"/>
  <joint name="pivot" type="revolute">
    <parent link="frame"/><child link="bob"/>
    <origin xyz="{xyz}" rpy="{rpy}"/>
    <axis xyz="{axis}"/>
    <limit lower="{lower}" upper="{upper}" effort="{effort}" velocity="100"/>
  </joint>
  <link name="bob">
    <inertial><origin xyz="0 0 -0.8"/><mass value="{mass}"/>
      <inertia ixx="{ixx}" ixy="0" ixz="0" iyy="{iyy}" iyz="0" izz="{izz}"/></inertial>
    {visual}
  </link>
</robot>
"""
_DEFAULTS = {
    "xyz": "0 0 0",
    "rpy": "0 0 0",
    "axis": "0 -1 0",
    "lower": "-6",
    "upper": "6",
    "effort": "100",
    "mass": "2.0",
    "ixx": "0",
    "iyy": "0",
    "izz": "0",
    "visual": "",
}


def urdf(**values: str) -> str:
    """The one-joint pendulum URDF with some values replaced (text, as in the file)."""
    unknown = set(values) - set(_DEFAULTS)
    assert not unknown, unknown
    return URDF.format(**{**_DEFAULTS, **values})


def mesh(filename: str) -> str:
    """A ``<visual>`` with one mesh file."""
    return f'<visual><geometry><mesh filename="{filename}"/></geometry></visual>'

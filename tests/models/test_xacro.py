"""The xacro safe mode: what passes, what is refused (file:line: expression), and that
``trusted=True`` really runs the file's code (each payload is proven live in a scratch folder)."""

from __future__ import annotations

import os
import re
from pathlib import Path
from xml.sax.saxutils import escape

import pytest

from exochain import ModelError, load_model
from exochain.models import _expressions, _xacro
from exochain.models._resources import BUILTIN_MODELS, urdf_dir
from exochain.models._xacro_expansion import MAX_ELEMENTS
from exochain.models.files import regenerate
from tests.hostile import payloads
from tests.hostile.payloads import BODY, xacro

NAMES = frozenset({"length", "mass", "mode", "xyz", "side"})


def _write(folder: Path, text: str, name: str = "evil.urdf.xacro") -> Path:
    path = folder / name
    path.parent.mkdir(parents=True, exist_ok=True)
    path.write_text(text, encoding="utf-8")
    return path


# -- the builtin models ------------------------------------------------------------------------


@pytest.mark.parametrize("name", [*BUILTIN_MODELS, "limb_mount"])
def test_builtin_models_pass_the_safe_mode_unchanged(name: str) -> None:
    path = urdf_dir() / f"{name}.urdf.xacro"
    assert _xacro.render(path, {}) == _xacro.render(path, {}, trusted=True)


def test_committed_urdfs_are_the_safe_renders() -> None:
    assert regenerate(check=True) == []  # regenerate renders in the safe mode


# -- code: live when trusted, refused by default ---------------------------------------------

CODE = {
    "python.vars escape via xacro.load_yaml": (payloads.touch, "attribute access"),
    "python.vars escape via load_yaml": (
        lambda marker: payloads.touch(marker, via="load_yaml"),
        "attribute access",
    ),
    "$(arg) default spliced into ${}": (payloads.arg_splice, "${$(arg code)}"),
    "property spliced into $(eval)": (payloads.eval_splice, "a substitution inside $(...)"),
}


@pytest.mark.parametrize("name", sorted(CODE))
def test_code_runs_when_trusted_and_is_refused_by_default(name: str, tmp_path: Path) -> None:
    build, fragment = CODE[name]
    marker = tmp_path / "PWNED"
    path = _write(tmp_path, build(str(marker)))
    _xacro.render(path, {}, trusted=True)
    assert marker.exists(), "the payload is not live: the test would prove nothing"
    marker.unlink()
    with pytest.raises(ModelError) as info:
        _xacro.render(path, {})
    message = str(info.value)
    assert message.startswith(f"{path}:"), message
    assert fragment in message and "--trust-xacro" in message and "\n" not in message
    assert not marker.exists()


def test_an_argument_value_is_code_inside_an_expression(tmp_path: Path) -> None:
    path = _write(
        tmp_path,
        xacro('  <xacro:arg name="w" default="0.2"/>\n  <link name="l${$(arg w) / 2}"/>\n' + BODY),
    )
    assert 'name="l0.1"' in _xacro.render(path, {})
    assert 'name="l0.3"' in _xacro.render(path, {"w": 0.6})
    marker = tmp_path / "PWNED"
    with pytest.raises(ModelError, match=r"evil\.urdf\.xacro:4: \$\{\$\(arg w\) / 2\}: attr"):
        load_model(path, w=payloads.system(f"touch {marker}"))
    assert not marker.exists()


def test_environment_and_local_files_do_not_leak(
    tmp_path: Path, monkeypatch: pytest.MonkeyPatch
) -> None:
    monkeypatch.setenv("EXOCHAIN_TEST_SECRET", "hunter2")
    (tmp_path / "secret.yaml").write_text("token: hunter3\n", encoding="utf-8")
    leaks = {
        '<link name="$(env EXOCHAIN_TEST_SECRET)"/>': ("hunter2", "$(env) reads the environment"),
        '<link name="x$(optenv EXOCHAIN_TEST_SECRET)"/>': ("hunter2", "$(optenv) reads"),
        "<link name=\"${xacro.load_yaml('secret.yaml')}\"/>": ("hunter3", "attribute access"),
        "<link name=\"${load_yaml('secret.yaml')}\"/>": ("hunter3", "calling 'load_yaml'"),
    }
    for line, (secret, fragment) in leaks.items():
        path = _write(tmp_path, xacro(f"  {line}\n"))
        assert secret in _xacro.render(path, {}, trusted=True)  # live
        with pytest.raises(ModelError, match=r"evil\.urdf\.xacro:3: ") as info:
            _xacro.render(path, {})
        assert fragment in str(info.value)


# -- the expression language -------------------------------------------------------------------

ACCEPTED = [
    "1",
    "-2.5e-3",
    "'absolute'",
    "mass * (length * 0.5)**2",
    "-length / 2 + 1 // 3 - 7 % 4",
    "mode == 'absolute'",
    "mode in ('absolute', 'relative')",
    "mode not in ['a', 'b'] and not (mass > 1 or length <= 2)",
    "1 if mass > 0 else 2",
    "2 * pi",
    "sin(pi / 2) + cos(0) + tan(0) + asin(0) + acos(1) + atan(0) + atan2(1, 1)",
    "sqrt(2) * exp(1) * log(3) * radians(90) * degrees(1) * abs(-1) * floor(2.5) * ceil(1.5)",
    "min(mass, 1) + max(length, 2, 3)",
    "xyz[0] + xyz[-1] + side[1:3]",
    "True and not False",
    "mass ** -2",
]

REFUSED = {
    "python.vars(python)": "attribute access",
    "xacro.load_yaml('x.yaml')": "attribute access",
    "mass.real": "attribute access",
    "__import__('os')": "calling '__import__' is not allowed",
    "_x + 1": "the name '_x' is not allowed",
    "len('abc')": "calling 'len' is not allowed",
    "str(mass)": "calling 'str' is not allowed",
    "load_yaml('x')": "calling 'load_yaml' is not allowed",
    "(lambda: 1)()": "a lambda",
    "(1)()": "calling the result of an expression",
    "lambda: 1": "a lambda",
    "[m for m in mass]": "a comprehension",
    "{1: 2}": "the syntax Dict",
    "python": "'python' is not declared",
    "xacro": "'xacro' is not declared",
    "undeclared + 1": "'undeclared' is not declared",
    "sin": "only allowed in a call",
    "sin(x=1)": "keyword or starred",
    "max(*mass)": "keyword or starred",
    "other[0]": "a subscript of anything but a declared name",
    "mass[length]": "a subscript by anything but a constant",
    "'abc'[0]": "a subscript of anything but a declared name",
    "9**9**9": "a power's exponent must be a number constant",
    "2 ** mass": "a power's exponent must be a number constant",
    "(mass ** 2) ** 3": "a power of a power",
    "'a' * 10**9": "repeating a string",
    "'%999999999d' % 1": "%-formatting a string",
    "f'{mass}'": "an f-string",
    "(x := 1)": "an assignment expression",
    "b'x'": "the constant b'x'",
    "1j": "the constant 1j",
    "None": "the constant None",
    "mass <<= 1": "not an expression",
    "mass << 1": "the syntax LShift",
    "": "not an expression",
}


@pytest.mark.parametrize("source", ACCEPTED)
def test_the_safe_language_accepts(source: str) -> None:
    _expressions.check(source, NAMES)


@pytest.mark.parametrize("source", sorted(REFUSED))
def test_the_safe_language_refuses(source: str) -> None:
    with pytest.raises(_expressions.Refused, match=_escape(REFUSED[source])):
        _expressions.check(source, NAMES)


def _escape(text: str) -> str:
    return re.escape(text)


def test_accepted_expressions_render_as_xacro_renders_them(tmp_path: Path) -> None:
    properties = (
        '  <xacro:property name="mass" value="2.0"/>\n  <xacro:property name="length" value="3"/>\n'
        '  <xacro:property name="mode" value="absolute"/>\n'
        '  <xacro:property name="xyz" value="abcdef"/>\n'
        '  <xacro:property name="side" value="left"/>\n'
    )
    links = "".join(
        f'  <link name="l{i}"><visual><origin xyz="${{{escape(source)}}} 0 0"/></visual></link>\n'
        for i, source in enumerate(s for s in ACCEPTED if "abs(" not in s)  # xacro: no abs
    )
    path = _write(tmp_path, xacro(properties + links))
    assert _xacro.render(path, {}) == _xacro.render(path, {}, trusted=True)


SUBSTITUTIONS = {
    "$(find exochain)": "$(find) looks up ROS packages",
    "$(dirname)": "$(dirname) writes an absolute local path",
    "$(cwd)": "$(cwd) writes an absolute local path",
    "$(eval open)": "the name 'open' is not declared",
    "$(eval ${x})": "a substitution inside $(...)",
    "$(arg ${x})": "a substitution inside $(...)",
    "$(anything x)": "the substitution $(anything) is not allowed",
    "${$(env HOME)}": "only $(arg NAME) is allowed inside ${...}",
    "${$(arg nope)}": "the argument 'nope' is not declared",
    "${$(arg computed)}": "$(arg computed) inside ${...} needs a literal default",
}


@pytest.mark.parametrize("text", sorted(SUBSTITUTIONS))
def test_substitutions_other_than_arg_and_eval_are_refused(text: str, tmp_path: Path) -> None:
    body = (
        '  <xacro:property name="x" value="1"/>\n  <xacro:arg name="computed" default="${x}"/>\n'
        f'  <link name="{text}"/>\n'
    )
    path = _write(tmp_path, xacro(body))
    with pytest.raises(ModelError) as info:
        _xacro.render(path, {})
    assert str(info.value).startswith(f"{path}:5: {text}: {SUBSTITUTIONS[text]}")


def test_arg_and_a_checked_eval_pass(tmp_path: Path) -> None:
    body = '  <xacro:arg name="n" default="3"/>\n  <link name="a$(arg n)b$(eval n * 2 + 1)"/>\n'
    path = _write(tmp_path, xacro(body + BODY))
    assert 'name="a3b7"' in _xacro.render(path, {})


def test_the_message_names_the_line_inside_a_text(tmp_path: Path) -> None:
    text = xacro(
        '  <xacro:property name="m" value="1"/>\n'
        "  <exochain>\n    first ${m}\n    second\n    third ${m.imag} end\n  </exochain>\n"
    )
    path = _write(tmp_path, text)
    with pytest.raises(ModelError, match=rf"^{_escape(str(path))}:7: \$\{{m\.imag\}}: attribute"):
        _xacro.render(path, {})


def test_comments_are_checked_only_where_xacro_evaluates_them(tmp_path: Path) -> None:
    comment = "  <!-- ${python.vars(python)} -->\n"
    path = _write(tmp_path, xacro(comment + BODY))
    _xacro.render(path, {})  # an ordinary comment is not evaluated
    path = _write(tmp_path, xacro("  <!-- xacro:eval-comments -->\n" + comment + BODY))
    with pytest.raises(ModelError, match=r"evil\.urdf\.xacro:4: .*attribute access"):
        _xacro.render(path, {})


# -- declarations ------------------------------------------------------------------------------

DECLARATIONS = {
    '<xacro:property name="python" value="1"/>': "'python' shadows one of xacro's global",
    '<xacro:property name="sin" value="1"/>': "'sin' shadows",
    '<xacro:macro name="m" params="load_yaml:=^"/>': "'load_yaml' shadows",
    '<xacro:property name="${1}" value="1"/>': "<xacro:property name='${1}'> is computed",
    '<xacro:element xacro:name="xacro:include" filename="/etc/passwd"/>': "xacro:element named",
    '<xacro:element xacro:name="${1}"/>': "is computed",
    '<xacro:call macro="${1}"/>': "<xacro:call macro='${1}'> is computed",
    '<xacro:macro name="m" params="__x"/>': "macro parameter '__x'",
    '<xacro:include filename="no.xacro" ns="python" optional="true"/>': "'python' shadows",
    '<xacro:include filename="no.xacro" ns="${1}" optional="true"/>': "ns='${1}'> is computed",
}


@pytest.mark.parametrize("line", sorted(DECLARATIONS))
def test_declarations_the_safe_mode_cannot_follow_are_refused(line: str, tmp_path: Path) -> None:
    path = _write(tmp_path, xacro(f"  {line}\n"))
    with pytest.raises(ModelError, match=_escape(DECLARATIONS[line])):
        _xacro.render(path, {})


def test_a_doctype_is_refused_with_its_line(tmp_path: Path) -> None:
    text = '<?xml version="1.0"?>\n<!DOCTYPE r [<!ENTITY m "1">]>\n<robot name="r"/>\n'
    path = _write(tmp_path, text)
    with pytest.raises(ModelError, match=r"evil\.urdf\.xacro:2: a DOCTYPE/ENTITY declaration"):
        _xacro.render(path, {})
    with pytest.raises(ModelError, match="DOCTYPE"):
        _xacro.render(path, {}, trusted=True)  # declarations are refused whatever the trust


# -- includes ----------------------------------------------------------------------------------


def test_includes_from_the_models_folder_and_exochains_pass(tmp_path: Path) -> None:
    _write(
        tmp_path,
        '<robot xmlns:xacro="http://www.ros.org/wiki/xacro">'
        '<xacro:property name="w" value="0.5"/></robot>',
        "parts/props.xacro",
    )
    inertia = urdf_dir() / "macros" / "inertia.xacro"
    body = (
        '  <xacro:include filename="parts/props.xacro"/>\n'
        f'  <xacro:include filename="{inertia}"/>\n  <link name="w${{w}}"/>\n'
    )
    path = _write(tmp_path, xacro(body))
    assert 'name="w0.5"' in _xacro.render(path, {})


INCLUDES = {
    "/etc/passwd": "lies outside the model's folders",
    "../outside.xacro": "lies outside the model's folders",
    "*.xacro": "is a glob",
    "${'parts.xacro'}": "is computed",
    "$(arg f)": "is computed",
    "evil.urdf.xacro": "includes itself",
    "fifo.xacro": "is not a regular file",
}


@pytest.mark.parametrize("spec", sorted(INCLUDES))
def test_includes_are_refused(spec: str, tmp_path: Path) -> None:
    folder = tmp_path / "model"
    _write(tmp_path, xacro(""), "outside.xacro")
    folder.mkdir()
    os.mkfifo(folder / "fifo.xacro")
    body = f'  <xacro:arg name="f" default="x"/>\n  <xacro:include filename="{spec}"/>\n'
    path = _write(folder, xacro(body))
    with pytest.raises(ModelError, match=_escape(INCLUDES[spec])):
        _xacro.render(path, {})


def test_an_include_inside_a_macro_and_an_included_doctype_are_refused(tmp_path: Path) -> None:
    _write(tmp_path, '<?xml version="1.0"?>\n<!DOCTYPE r>\n<robot/>\n', "part.xacro")
    path = _write(tmp_path, xacro('  <xacro:include filename="part.xacro"/>\n'))
    with pytest.raises(ModelError, match=r"part\.xacro:2: a DOCTYPE"):
        _xacro.render(path, {})
    path = _write(
        tmp_path,
        xacro('  <xacro:macro name="m"><xacro:include filename="part.xacro"/></xacro:macro>\n'),
    )
    with pytest.raises(ModelError, match="an include inside a macro"):
        _xacro.render(path, {})


# -- expansion ---------------------------------------------------------------------------------


def test_recursive_macros_are_refused(tmp_path: Path) -> None:
    direct = '  <xacro:macro name="m" params="n"><xacro:m n="${n + 1}"/></xacro:macro>\n'
    mutual = (
        '  <xacro:macro name="a"><xacro:b/></xacro:macro>\n'
        '  <xacro:macro name="b"><xacro:a/></xacro:macro>\n'
    )
    cases = [
        (direct + '  <xacro:m n="0"/>\n', "m -> m"),
        (mutual + "  <xacro:a/>\n", "a -> b -> a"),
    ]
    for body, chain in cases:
        path = _write(tmp_path, xacro(body))
        with pytest.raises(ModelError, match=_escape(f"calls itself ({chain})")):
            _xacro.render(path, {})


@pytest.mark.parametrize("bomb", [payloads.macro_bomb, payloads.block_bomb])
def test_expansion_bombs_are_refused_small_ones_render(bomb: object, tmp_path: Path) -> None:
    build = bomb  # type: ignore[assignment]
    small = _write(tmp_path, build(3), "small.urdf.xacro")  # type: ignore[operator]
    assert _xacro.render(small, {}).count('<link name="x"/>') == 4**3  # as xacro expands it
    levels = next(n for n in range(20) if 4**n > MAX_ELEMENTS)
    path = _write(tmp_path, build(levels))  # type: ignore[operator]
    with pytest.raises(ModelError, match=rf"expands to more than {MAX_ELEMENTS} elements"):
        _xacro.render(path, {})


def test_includes_many_times_over_are_bounded_quickly(tmp_path: Path) -> None:
    include = '<xacro:include filename="f{n}.xacro"/>'
    for n in range(40):  # f0 includes f1 twice, ... : 2**40 inclusions
        body = include.format(n=n + 1) * 2 if n < 39 else '<link name="x"/>'
        _write(
            tmp_path,
            f'<robot xmlns:xacro="http://www.ros.org/wiki/xacro">{body}</robot>',
            f"f{n}.xacro",
        )
    path = _write(tmp_path, xacro(include.format(n=0)))
    with pytest.raises(ModelError, match="expands to more than"):
        _xacro.render(path, {})


def test_thousands_of_nested_macros_are_refused_without_a_traceback(tmp_path: Path) -> None:
    macros = "".join(
        f'<xacro:macro name="m{n}"><xacro:m{n - 1}/></xacro:macro>' for n in range(1, 3000)
    )
    path = _write(
        tmp_path,
        xacro('<xacro:macro name="m0"><link name="x"/></xacro:macro>' + macros + "<xacro:m2999/>"),
    )
    with pytest.raises(ModelError, match="nested too deeply"):
        _xacro.render(path, {})


def test_an_include_in_a_property_block_and_fullwidth_names_are_refused(tmp_path: Path) -> None:
    block = '  <xacro:property name="b"><xacro:include filename="x.xacro"/></xacro:property>\n'
    path = _write(tmp_path, xacro(block))
    with pytest.raises(ModelError, match="an include inside a macro or a property block"):
        _xacro.render(path, {})
    path = _write(tmp_path, xacro('  <xacro:macro name="m" params="\uff53\uff49\uff4e"/>\n'))
    with pytest.raises(ModelError, match="'sin' shadows"):  # Python reads it as sin
        _xacro.render(path, {})

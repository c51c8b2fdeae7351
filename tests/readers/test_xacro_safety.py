"""xacro expressions: the safe evaluator refuses code by name, computes what vehicles use.

The constructs of the "allowed" cases are those of real vehicle descriptions (UUV
Simulator's RexROV, DAVE, LAUV, ECA A9: names, numbers, ``* / + -``, ``==`` in
``xacro:if``, ``$(arg)``), plus the rest of what docs/urdf.md lists; each is compared
with the xacro package's own ``eval`` (``trust_xacro=True``).
"""

import math
from xml.sax.saxutils import escape

import pytest

from uvms_pin.cli import EXIT_ERROR, main
from uvms_pin.errors import URDFError
from uvms_pin.readers.safe_xml import read_urdf
from uvms_pin.readers.xacro_eval import MAX_DEPTH, XacroRefusal, evaluate
from uvms_pin.readers.xacro_source import expand_xacro
from uvms_pin.system import UVMS

pytest.importorskip("xacro")

HEAD = '<?xml version="1.0"?>\n<robot name="r" xmlns:xacro="http://www.ros.org/wiki/xacro">\n'
HINT = "a xacro file is a program: pass trust_xacro=True / --trust-xacro"

MODEL = HEAD + """  <xacro:arg name="mass" default="80"/>
  <link name="vehicle">
    <inertial><mass value="{mass}"/>
      <inertia ixx="1" ixy="0" ixz="0" iyy="1" iyz="0" izz="1"/></inertial>
    <collision><geometry><box size="0.7 0.5 0.5"/></geometry></collision>
  </link>
</robot>
"""


def _doc(tmp_path, body: str, name: str = "robot.urdf.xacro"):
    path = tmp_path / name
    path.write_text(HEAD + body + "\n</robot>\n")
    return path


def _text(expression: str) -> str:
    """A ``<v>`` element whose text is the expression (XML-escaped)."""
    return f"<v>{escape(expression)}</v>"


def _through_eval(python: str) -> str:
    """``$(eval PYTHON)`` written as xacro allows: ')' cannot appear in ``$(...)``, so the
    code comes from a ``${'...'}`` string literal with ``\\x29`` escapes."""
    literal = "".join(f"\\x{ord(c):02x}" if c in ")}'\\" else c for c in python)
    return f"$(eval ${{'{literal}'}})"


def _payload(tmp_path) -> str:
    return str(tmp_path / "PWNED")


def _attacks(p: str) -> dict[str, tuple[str, str]]:
    """name -> (xacro body, refused construct)."""
    return {
        "import": (_text(f"${{__import__('os').system('touch {p}')}}"),
                   "call of '__import__'"),
        "environ": (_text("${__import__('os').environ['HOME']}"), "call of '__import__'"),
        "exec": (_text(f"${{exec(\"open('{p}', 'w')\")}}"), "call of 'exec'"),
        "eval": (_text(f"${{eval(\"open('{p}', 'w')\")}}"), "call of 'eval'"),
        "open": (_text(f"${{open('{p}', 'w')}}"), "call of 'open'"),
        "subclasses": (_text("${().__class__.__base__.__subclasses__()}"),
                       "attribute '__subclasses__'"),
        "dunder name": (_text("${__builtins__}"), "name '__builtins__'"),
        "getattr": (_text("${getattr(1, 'real')}"), "call of 'getattr'"),
        "python.type": (_text("${python.type(1)}"), "call of 'python.type'"),
        "str method": (_text("${'%s'.encode()}"), "attribute 'encode' of a str"),
        "lambda": (_text("${(lambda: 1)()}"), "lambda"),
        "comprehension": (_text("${[x for x in [1, 2]]}"), "a list comprehension"),
        "walrus": (_text("${(y := 1)}"), "':=' (assignment)"),
        "f-string": (_text("${f'x'}"), "an f-string"),
        "function as argument": (_text("${max([1], key=python.vars)}"),
                                 "a function as an argument of 'max'"),
        "huge string": (_text("${'a' * 10**7}"), "a sequence of more than 1000000 items"),
        "huge integer": (_text("${9**9**9}"), "an integer of more than 100000 bits"),
        "eval exec": (_text(_through_eval(f"exec(\"open('{p}', 'w')\")")), "call of 'exec'"),
        "eval open": (_text(_through_eval(f"open('{p}', 'w')")), "call of 'open'"),
        "eval env": (_text(_through_eval("env('HOME')")), "call of 'env'"),
        "env": (_text("$(env HOME)"), "reading an environment variable with $(env)"),
        "optenv": (_text("$(optenv HOME x)"), "reading an environment variable with $(optenv)"),
        "property": (f'<xacro:property name="p" value="${{open(\'{p}\', \'w\')}}"/>'
                     + _text("${p}"), "call of 'open'"),
        "macro default": (f'<xacro:macro name="m" params="x:=${{open(\'{p}\',\'w\')}}">'
                          f'{_text("${x}")}</xacro:macro><xacro:m/>', "call of 'open'"),
    }


ATTACKS = sorted(_attacks("P"))


@pytest.mark.parametrize("name", ATTACKS)
def test_attack_is_refused_by_name(tmp_path, name):
    body, construct = _attacks(_payload(tmp_path))[name]
    path = _doc(tmp_path, body)
    with pytest.raises(URDFError) as caught:
        UVMS.from_urdf(path)
    message = str(caught.value)
    assert "\n" not in message
    assert message.startswith(f"file '{path}': xacro expression '")
    assert f": {construct}" in message and "is not allowed; " + HINT in message
    assert not (tmp_path / "PWNED").exists()


def test_macro_and_include_are_named(tmp_path):
    (tmp_path / "parts.xacro").write_text(
        HEAD + '<xacro:macro name="part">' + _text("${open('x')}") + "</xacro:macro></robot>")
    path = _doc(tmp_path, '<xacro:include filename="parts.xacro"/><xacro:part/>')
    with pytest.raises(URDFError, match=r"xacro expression 'open\('x'\)' in macro 'part': "
                                        "call of 'open' is not allowed"):
        read_urdf(path)
    (tmp_path / "parts.xacro").write_text(HEAD + _text("${open('y')}") + "</robot>")
    with pytest.raises(URDFError, match=r"xacro expression 'open\('y'\)' \(file \S*parts.xacro "
                                        r"<- \S*robot.urdf.xacro\): call of 'open'"):
        read_urdf(path)


def test_the_eval_attack_is_real_and_trust_runs_it(tmp_path):
    """Without the evaluator the ``$(eval ...)`` payload runs (it creates a file)."""
    path = _doc(tmp_path, _text(_through_eval(f"exec(\"open('{_payload(tmp_path)}', 'w')\")")))
    with pytest.raises(URDFError, match="call of 'exec' is not allowed"):
        expand_xacro(path)
    assert not (tmp_path / "PWNED").exists()
    expand_xacro(path, trust_xacro=True)
    assert (tmp_path / "PWNED").exists()


@pytest.mark.cli
@pytest.mark.parametrize("command", [["info"], ["simulate", "--duration", "0.01"]])
def test_cli_refuses_in_one_line_and_the_payload_does_not_run(tmp_path, capsys, command):
    p = _payload(tmp_path)
    path = _doc(tmp_path, _text(_through_eval(f"exec(\"open('{p}', 'w')\")")))
    out = str(tmp_path / "t.npz")
    argv = [command[0], str(path), *command[1:]] + (["-o", out] if command[0] != "info" else [])
    assert main(argv) == EXIT_ERROR
    err = capsys.readouterr().err
    assert "Traceback" not in err and len(err.strip().splitlines()) == 1
    assert "call of 'exec' is not allowed" in err and "--trust-xacro" in err
    assert not (tmp_path / "PWNED").exists()


BENIGN = "${[m for m in [$(arg mass)]][0]}"  # a comprehension: refused, harmless


def test_trust_runs_a_benign_expression_api(tmp_path):
    path = tmp_path / "robot.urdf.xacro"
    path.write_text(MODEL.format(mass=BENIGN))
    with pytest.raises(URDFError, match="a list comprehension is not allowed"):
        UVMS.from_urdf(path)
    assert UVMS.from_urdf(path, trust_xacro=True).total_mass == pytest.approx(80.0)
    assert UVMS.from_urdf(path, trust_xacro=True,
                          xacro_args={"mass": "90"}).total_mass == pytest.approx(90.0)


@pytest.mark.cli
@pytest.mark.parametrize("command", [["info"], ["check", "--states", "1"]])
def test_trust_xacro_flag(tmp_path, capsys, command):
    path = tmp_path / "robot.urdf.xacro"
    path.write_text(MODEL.format(mass=BENIGN))
    argv = [command[0], str(path), *command[1:], "--arg", "mass:=95"]
    assert main(argv) == EXIT_ERROR
    assert "a list comprehension is not allowed" in capsys.readouterr().err
    assert main([*argv, "--trust-xacro"]) == 0
    out = capsys.readouterr().out
    if command[0] == "info":
        assert "mass 95 kg" in out


YAML = """mass: 12.5
name: thruster
arm:
  links: [0.1, 0.2, 0.3]
angle: !degrees 90
"""

ALLOWED = {  # expression -> value printed by plain xacro
    "${2 * 3 + 1 - 4 / 2 // 1 % 5 ** 2}": "5.0",
    "${-L + +L * 2}": "0.5",
    "${7 // 2 + 7 % 3 + 2 ** 3 + (5 & 3) + (5 | 2) + (5 ^ 1) + (1 << 3) + (8 >> 1) + ~0}":
        "35",
    "${sin(pi / 2) + cos(0) + tan(0) + asin(0) + acos(1) + atan(0) + atan2(0, 1)}": "2.0",
    "${sqrt(16) + exp(0) + log(e) + log10(100) + pow(2, 3) + fabs(-1)}": "17.0",
    "${floor(2.5) + ceil(2.5) + radians(180) / pi + degrees(pi) / 180 + hypot(3, 4)}": "12.0",
    "${math.pi == pi and math.sqrt(4) == 2}": "True",
    "${max(1, 2) + min(3, 4) + round(2.567, 2) + int('3') + float('1.5') + len('abc')}":
        str(2 + 3 + 2.57 + 3 + 1.5 + 3),
    "${python.abs(-2) + abs_value}": "5",
    "${str(1) + 'a' * 2 + '%.2f' % L + 'abc'[1:] + str(bool(0))}": "1aa0.50bcFalse",
    "${'%s-%d' % ('x', 3)}": "x-3",
    "${[1, 2, 3][1] + (4, 5)[0] + [1, 2, 3][-1]}": "9",
    "${'a' if L > 0 else 'b'}": "a",
    "${1 < L + 1 < 2 and not L == 1 or False}": "True",
    "${'a' in 'abc' and 3 not in [1, 2] and None is None}": "True",
    "${inertial_reference_frame == 'world'}": "True",
    "$(arg side)": "left",
    "${'$(arg side)' == 'left'}": "True",
    "${xacro.arg('side')}": "left",
    "$(eval 1 + 2)": "3",
    "$(eval count * 2)": "6",
    "$(eval side == 'left' and count > 2)": "True",
    "${props['mass'] * 2}": "25.0",
    "${props.mass + props.arm.links[0]}": "12.6",
    "${props['arm']['links'][1:]}": "[0.2, 0.3]",
    "${props.name}": "thruster",
    "${props.angle == pi / 2}": "True",
    "${xacro.load_yaml('props.yaml')['mass']}": "12.5",
    "${inf > 1e308 and nan != nan}": "True",
    "${'rexrov/base_link'.split('/')[0]}": "rexrov",
    "${inertial_reference_frame.upper() + inertial_reference_frame.replace('w', 'W')}":
        "WORLDWorld",
    "${'/'.join(['a', inertial_reference_frame]).startswith('a/')}": "True",
}

SETUP = """<xacro:arg name="side" default="left"/>
<xacro:arg name="count" default="3"/>
<xacro:property name="L" value="0.5"/>
<xacro:property name="abs_value" value="${python.abs(-3)}"/>
<xacro:property name="inertial_reference_frame" value="world"/>
<xacro:property name="props" value="${load_yaml('props.yaml')}"/>
"""


def test_allowed_constructs_evaluate_as_plain_xacro(tmp_path):
    (tmp_path / "props.yaml").write_text(YAML)
    body = SETUP + "\n".join(_text(e) for e in ALLOWED)
    body += ('\n<xacro:if value="${L > 0.1 and not L == 1}"><yes/></xacro:if>'
             '\n<xacro:unless value="${L &lt; 0 or L != L}"><also/></xacro:unless>'
             "\n<xacro:if value=\"${inertial_reference_frame == 'world_ned'}\"><no/></xacro:if>")
    path = _doc(tmp_path, body)
    safe = expand_xacro(path)
    assert safe == expand_xacro(path, trust_xacro=True)
    values = [line.strip()[3:-4] for line in safe.splitlines() if line.strip().startswith("<v>")]
    assert dict(zip(ALLOWED, values)) == ALLOWED
    assert "<yes/>" in safe and "<also/>" in safe and "<no/>" not in safe


def test_vehicle_style_macro_matches_plain_xacro(tmp_path):
    """The shape of UUV Simulator's thruster and inertia macros."""
    body = """<xacro:property name="d2r" value="${pi/180}"/>
<xacro:property name="mass" value="1850"/>
<xacro:macro name="box_inertial" params="x y z mass *origin">
  <inertial><mass value="${mass}"/><xacro:insert_block name="origin"/>
    <inertia ixx="${0.0833333 * mass * (y*y + z*z)}" ixy="0.0" ixz="0.0"
             iyy="${0.0833333 * mass * (x*x + z*z)}" iyz="0.0"
             izz="${0.0833333 * mass * (x*x + y*y)}"/></inertial>
</xacro:macro>
<xacro:macro name="thruster" params="namespace thruster_id *origin">
  <joint name="${namespace}/thruster_${thruster_id}_joint" type="continuous">
    <xacro:insert_block name="origin"/></joint>
</xacro:macro>
<link name="base"><xacro:box_inertial x="2.6" y="1.5" z="1.6" mass="${mass}">
  <origin xyz="0 0 0" rpy="0 ${-5*d2r+pi/3.0} 0"/></xacro:box_inertial></link>
<xacro:thruster namespace="rexrov" thruster_id="0">
  <origin xyz="-0.89 0.38 -0.09" rpy="0 ${-0.5*pi} ${0.25*pi}"/></xacro:thruster>"""
    path = _doc(tmp_path, body)
    safe = expand_xacro(path)
    assert safe == expand_xacro(path, trust_xacro=True)
    assert 'name="rexrov/thruster_0_joint"' in safe
    assert f'izz="{0.0833333 * 1850 * (2.6 * 2.6 + 1.5 * 1.5)}"' in safe


def _lookup(table):
    return table.__getitem__


@pytest.mark.parametrize(("expression", "construct"), [
    ("'ab' * 600000", "a sequence of more than"),
    ("['a' * 1000] * 1001", "a sequence of more than"),
    ("s + s", "a sequence of more than"),
    ("1 << 200000", "an integer of more than"),
    ("'%*d' % (5, 1)", "width '*'"),
    ("'%2000000d' % 1", "a '%' format of more than"),
    ("-" * (MAX_DEPTH + 1) + "1", f"nesting deeper than {MAX_DEPTH}"),
    ("b'x'", "the literal bytes"),
    ("[*s]", "'*' unpacking"),
    ("max(*[1, 2])", "'*' unpacking"),
    ("{**s}", "'**' unpacking"),
    ("1 @ 2", "operator '@'"),
    ("s._x", "attribute '_x'"),
    ("'{0.__class__}'.format(s)", "a format field that reads an attribute or an item"),
    ("'{0[0]}'.format(s)", "a format field that reads an attribute or an item"),
    ("'{:{w}}'.format(1, w=5)", "a format field that reads an attribute or an item"),
    ("'{:2000000}'.format(1)", "a format of more than"),
    ("s.replace('a', 'bb')", "a string of more than"),
    ("s.encode()", "attribute 'encode' of a str"),
    ("('x' * 1000).join('y' * 10000)", "a string of more than"),
    ("('{0}' * 1000).format('a' * 10000)", "a format of more than"),
])
def test_evaluator_bounds_and_refusals(expression, construct):
    with pytest.raises(XacroRefusal, match=r"is not allowed") as caught:
        evaluate(expression, _lookup({"s": "a" * 600000, "max": max}))
    assert construct in caught.value.construct


def test_evaluator_keeps_python_errors_and_values():
    with pytest.raises(NameError, match="name 'undefined' is not defined"):
        evaluate("undefined + 1", _lookup({}))
    with pytest.raises(ZeroDivisionError):
        evaluate("1 / 0", _lookup({}))
    assert evaluate("2 ** 10 + len(s)", _lookup({"s": "abc", "len": len})) == 1027
    assert evaluate("sin(x)", _lookup({"sin": math.sin, "x": 0.5})) == math.sin(0.5)
    assert evaluate("1 < 2 < 0", _lookup({})) is False
    assert evaluate("0 or '' or 'x'", _lookup({})) == "x"


def test_yaml_unit_tags_do_not_outlive_the_expansion(tmp_path):
    """xacro's ``load_yaml`` registers ``!degrees`` (an evaluated expression) on
    ``yaml.SafeLoader``; after the expansion a ``yaml.safe_load`` refuses the tag again."""
    yaml = pytest.importorskip("yaml")
    (tmp_path / "props.yaml").write_text(YAML)
    path = _doc(tmp_path, SETUP + _text("${props.angle}"))
    assert str(math.pi / 2) in expand_xacro(path)
    with pytest.raises(yaml.constructor.ConstructorError, match="!degrees"):
        yaml.safe_load("angle: !degrees 90")


def test_other_xacro_errors_are_one_line(tmp_path):
    """xacro appends "\\nwhen evaluating expression ..."; the error keeps one line."""
    path = _doc(tmp_path, _text("${undefined_symbol + 1}"))
    with pytest.raises(URDFError) as caught:
        expand_xacro(path)
    assert "\n" not in str(caught.value)
    assert "name 'undefined_symbol' is not defined when evaluating expression" in str(caught.value)

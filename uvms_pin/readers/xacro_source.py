"""Expand a ``.xacro`` description into URDF text with the ``xacro`` package (optional).

``pip install uvms-pin[xacro]`` installs the pure-Python ``xacro`` from PyPI.
:func:`expand_xacro` runs it with

* the arguments given (``--arg name:=value``, ``xacro_args={"name": "value"}``); one
  that no ``<xacro:arg>`` of the file or its includes declares is refused (xacro
  itself would ignore it);
* ``$(find NAME)`` resolved to the package roots of :func:`uvms_pin.readers.meshes.mesh_roots`
  (``--package-path NAME=DIR``, an installed ``example-robot-data``), never ROS's index;
* the file rule of every file named inside another file: each ``xacro:include`` and
  ``load_yaml`` must lie (real path) inside the xacro file's folder or a package root,
  and every included XML document passes the same DTD/entity check as a URDF before
  xacro parses it.

* the expressions ``${...}`` and ``$(eval ...)`` computed by the safe evaluator of
  :mod:`uvms_pin.readers.xacro_eval` (arithmetic, math functions, properties, arguments,
  comparisons, conditions, strings, ``load_yaml`` data), and ``$(env)``/``$(optenv)``
  refused: a xacro file is a program, and with the xacro package's own ``eval`` it could
  run any Python code. ``trust_xacro=True`` (``--trust-xacro``) lets the xacro package
  evaluate them, for a file you trust.

Errors name the file, the macro being expanded and the include chain, as one
:class:`uvms_pin.errors.URDFError`. The xacro package keeps its state in module globals,
so expansions are serialized by a lock (one at a time; thread-safe); the evaluator is put
in place under that lock and the package's own restored afterwards.
"""

from __future__ import annotations

import builtins
import contextlib
import re
import threading
import warnings
from collections.abc import Callable, Iterator, Mapping
from pathlib import Path
from typing import Any

import defusedxml.ElementTree as SafeET
from defusedxml import DefusedXmlException

from uvms_pin._files import resolve_inside
from uvms_pin.errors import ExportError, UnsafeXMLError, URDFError, UVMSWarning
from uvms_pin.readers.meshes import mesh_roots
from uvms_pin.readers.xacro_eval import ALLOWED_FUNCTIONS, XacroRefusal, evaluate
from uvms_pin.readers.xml_text import read_xml_file

__all__ = ["XACRO_SUFFIX", "expand_xacro", "is_xacro"]

XACRO_SUFFIX = ".xacro"
_LOCK = threading.Lock()
_CLASS_PREFIX = re.compile(r"^<class '[\w.]+'>:\s*")
_ARG_DECLARATION = re.compile(r"<xacro:arg\s[^>]*?name\s*=\s*[\"']([^\"']+)[\"']")
_TRUST_HINT = ("a xacro file is a program: pass trust_xacro=True / --trust-xacro to run it "
               "if you trust the file")


def is_xacro(path: str | Path) -> bool:
    """True for a file name ending in ``.xacro`` (``robot.urdf.xacro`` too)."""
    return str(path).endswith(XACRO_SUFFIX)


def expand_xacro(
    path: str | Path,
    *,
    xacro_args: Mapping[str, str] | None = None,
    package_paths: Mapping[str, str | Path] | None = None,
    trust_xacro: bool = False,
) -> str:
    """The URDF text of a xacro file.

    Args:
        path: The ``.xacro`` file.
        xacro_args: Values of its ``<xacro:arg>`` arguments, name -> text.
        package_paths: Package roots for ``$(find NAME)`` and ``package://``, name -> folder.
        trust_xacro: Evaluate ``${...}`` and ``$(eval ...)`` with the xacro package's
            Python ``eval`` (any code; ``$(env)`` allowed) instead of the safe evaluator
            of :mod:`uvms_pin.readers.xacro_eval`: only for a file you trust.

    Returns:
        The expanded document.

    Raises:
        URDFError: naming the file and macro when the package is missing, a file is
            outside the allowed roots, an argument or package is unknown, an expression
            uses a construct the safe evaluator refuses, or xacro fails.
        UnsafeXMLError: when a document declares a DTD or entities.
    """
    file = Path(path)
    label = str(file)
    try:
        import xacro
        import xacro.substitution_args as subst
    except ImportError as exc:
        raise URDFError("reading a .xacro file needs the xacro package: "
                        "pip install 'uvms-pin[xacro]'", path=label) from exc
    if not file.is_file():
        raise URDFError("no such xacro file", path=label)
    packages, allowed = mesh_roots(file, package_paths)

    def find(name: str) -> str:
        if name not in packages:
            known = ", ".join(sorted(packages)) or "none"
            raise xacro.XacroException(f"$(find {name}): unknown package (known: {known}); "
                                       f"give it with --package-path {name}=DIR")
        return str(packages[name])

    declared: set[str] = set()
    original_abs = xacro.abs_filename_spec
    original_parse = xacro.parse

    def checked_abs(spec: str) -> str:
        filename = original_abs(spec)
        try:
            resolve_inside(filename, allowed, what=f"'{spec}'")
        except ExportError as exc:
            raise xacro.XacroException(str(exc)) from exc
        return filename

    def checked_parse(inp, filename=None):  # xacro.parse.s signature
        if inp is None and filename is not None:
            text = _checked_include(xacro, filename, allowed, label)
            declared.update(_ARG_DECLARATION.findall(text))
            return original_parse(text)
        return original_parse(inp, filename)

    notes: list[str] = []
    patches: dict[tuple[Any, str], object] = {
        (xacro, "abs_filename_spec"): checked_abs, (xacro, "parse"): checked_parse,
        (subst, "_eval_find"): find, **_warnings_collected(xacro, notes)}
    if not trust_xacro:
        patches.update(_safe_evaluators(xacro, subst))
    with _LOCK, _yaml_tags_restored():
        saved = {key: getattr(*key) for key in patches}
        for (module, name), value in patches.items():
            setattr(module, name, value)
        try:
            doc = xacro.process_file(str(file.resolve()), mappings=dict(xacro_args or {}))
            unused = sorted(set(xacro_args or {}) - declared)
            if unused:
                raise URDFError(f"arguments {unused} are declared by no <xacro:arg> of the "
                                f"file or its includes (declared: {sorted(declared)})",
                                path=label)
            text = doc.toprettyxml(indent="  ")
        except URDFError:
            raise
        except Exception as exc:  # xacro raises assorted types (XacroException, NameError...)
            raise _expansion_error(exc, xacro, subst, label) from exc
        finally:
            for (module, name), value in saved.items():
                setattr(module, name, value)
    for note in dict.fromkeys(notes):  # each once, in order
        warnings.warn(f"file '{label}': xacro: {note}", UVMSWarning, stacklevel=2)
    return text


def _warnings_collected(xacro: Any, notes: list[str]) -> dict[tuple[Any, str], object]:
    """Patches that turn xacro's warnings into ``notes`` instead of lines on stderr.

    xacro prints a warning (``redefining global symbol: range``) and then the stack of
    macros and files it was in, one line each (``xacro.print_location``); here each
    becomes one line naming the innermost macro and file, given to the caller as a
    :class:`~uvms_pin.errors.UVMSWarning`.
    """

    def warning(*args: object, **_kwargs: object) -> None:
        notes.append(" ".join(str(a) for a in args))

    def print_location() -> None:
        if not notes:
            return
        where = []
        if xacro.macrostack:
            macro = xacro.macrostack[-1]
            where.append(f"in macro {macro.body.getAttribute('name')}")
        files = [f for f in (xacro.filestack or []) if f]
        if files:
            where.append(f"file {files[-1]}")
        if where:
            notes[-1] += f" ({', '.join(where)})"

    return {(xacro, "warning"): warning, (xacro, "print_location"): print_location}


@contextlib.contextmanager
def _yaml_tags_restored() -> Iterator[None]:
    """Undo the tags ``load_yaml`` adds to ``yaml.SafeLoader`` on leaving.

    Their values (``!degrees 90*pi`` ...) are evaluated by xacro: no later
    ``yaml.safe_load`` of the process should run them.
    """
    import yaml

    loader = yaml.SafeLoader
    own = loader.__dict__.get("yaml_constructors")
    loader.yaml_constructors = dict(loader.yaml_constructors)
    try:
        yield
    finally:
        if own is None:
            del loader.yaml_constructors
        else:
            loader.yaml_constructors = own


def _checked_include(xacro: Any, filename: str, allowed: Any, label: str) -> str:
    """The text of an included file: inside the allowed folders, without a DTD."""
    try:
        real = resolve_inside(Path(xacro.root_dir) / filename, allowed, what=f"'{filename}'")
    except ExportError as exc:
        raise xacro.XacroException(str(exc)) from exc
    try:  # decoded by its declared encoding, nesting bounded (as a URDF)
        text = read_xml_file(real, filename)
    except UnsafeXMLError:
        raise
    except URDFError as exc:
        raise xacro.XacroException(str(exc)) from exc
    try:
        SafeET.fromstring(text, forbid_dtd=True, forbid_entities=True, forbid_external=True)
    except DefusedXmlException as exc:
        raise UnsafeXMLError(f"'{filename}' declares a DTD, entities or external "
                             "references, which are refused", path=label) from exc
    except SafeET.ParseError as exc:
        raise xacro.XacroException(f"malformed XML in '{filename}': {exc}") from exc
    return text


def _safe_evaluators(xacro: Any, subst: Any) -> dict[tuple[Any, str], object]:
    """Replacements of the xacro package's evaluation functions (module, name) -> function.

    ``xacro.safe_eval`` computes ``${...}`` (and ``load_yaml``'s ``!degrees`` values),
    ``substitution_args._eval`` computes ``$(eval ...)``; ``_env``/``_optenv`` read the
    environment for ``$(env NAME)``/``$(optenv NAME)``.
    """
    dotted = (xacro.NameSpace, xacro.YamlDictWrapper)
    readers = (xacro._global_symbols["load_yaml"],  # files confined by checked_abs
               xacro._global_symbols["xacro"]["load_yaml"],
               xacro._global_symbols["xacro"]["arg"])

    def safe_eval(expr: str, symbols: Mapping[str, Any], _locals: object = None) -> Any:
        return evaluate(expr, symbols.__getitem__, dotted=dotted, functions=readers)

    def safe_subst_eval(text: str, context: dict[str, Any]) -> str:
        args = context.setdefault("arg", {})

        def arg(name: str) -> Any:
            return subst.convert_value(subst._eval_arg(name, args=args), "auto")

        def dirname() -> str:
            return subst._eval_dirname(context.get("filename"))

        names = subst._DictWrapper(args, {**subst._eval_dict, "arg": arg, "dirname": dirname})
        allowed_builtins = {name: f for f, name in ALLOWED_FUNCTIONS.items()
                            if getattr(builtins, name, None) is f}

        def lookup(name: str) -> Any:
            try:
                return names[name]
            except KeyError:  # Python's eval would look among the built-ins next
                return allowed_builtins[name]

        return str(evaluate(text, lookup, functions=(arg, dirname)))

    def refuse_environment(kind: str) -> Callable[..., str]:
        def refused(resolved: str, a: str, args: list[str], context: object) -> str:
            raise XacroRefusal(f"$({a})", f"reading an environment variable with $({kind})")
        return refused

    return {(xacro, "safe_eval"): safe_eval, (subst, "_eval"): safe_subst_eval,
            (subst, "_env"): refuse_environment("env"),
            (subst, "_optenv"): refuse_environment("optenv")}


def _refusal_in(exc: BaseException | None) -> XacroRefusal | None:
    """The :class:`XacroRefusal` that ``exc`` wraps (xacro wraps in ``exc.exc``), if any."""
    seen = 0
    while exc is not None and seen < 20:
        if isinstance(exc, XacroRefusal):
            return exc
        exc = getattr(exc, "exc", None) or exc.__cause__ or exc.__context__
        seen += 1
    return None


def _expansion_error(exc: Exception, xacro: Any, subst: Any, label: str) -> URDFError:
    """One-line error of a failed expansion, naming the macro and the include chain."""
    macros = [m.body.getAttribute("name") for m in (xacro.macrostack or [])]
    files = [str(f) for f in (xacro.filestack or []) if f]
    where = f" in macro '{macros[-1]}'" if macros else ""
    chain = f" (file {' <- '.join(reversed(files))})" if len(files) > 1 else ""
    refusal = _refusal_in(exc)
    if refusal is not None:
        return URDFError(f"xacro expression '{refusal.shown}'{where}{chain}: "
                         f"{refusal.construct} is not allowed; {_TRUST_HINT}", path=label)
    message = " ".join(str(exc).split()) or type(exc).__name__  # xacro adds line breaks
    message = _CLASS_PREFIX.sub("", message)  # XacroException's str names its own class
    if isinstance(exc, subst.ArgException):
        message = f"undefined argument {exc}; give it with --arg {exc}:=VALUE"
    return URDFError(f"xacro expansion failed{where}{chain}: {message}", path=label)

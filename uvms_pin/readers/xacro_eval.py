"""A safe evaluator of xacro expressions (``${...}`` and ``$(eval ...)``).

The ``xacro`` package evaluates every expression with Python's ``eval``, so a ``.xacro``
file is a program: ``$(eval ...)`` sees all of Python's built-ins (``exec``, ``open``),
and ``${...}``, without built-ins and names starting with ``__``, still calls whatever
function it reaches (``python.type``, ``python.vars``) and reads any other attribute.
:func:`evaluate` instead parses the expression with :mod:`ast` and walks the tree
itself, allowing only

* literals: numbers, strings, ``True``/``False``/``None``; list, tuple, dict and set
  displays;
* names, looked up in the caller's table (xacro properties, arguments, ``pi``, ``e``,
  ``inf``, ``nan`` ...), except names starting with ``__``;
* arithmetic (``+ - * / // % **``), bitwise operators, unary ``- + ~ not``,
  comparisons (``== != < <= > >= in not in is is not``), ``and``/``or``, ``a if c else b``,
  ``%``-formatting of a string;
* subscripts and slices of strings, lists, tuples and dicts (a ``load_yaml`` result:
  ``props['mass']``, ``props['arm'][0]``);
* dotted access ``a.b`` on the dict types the caller names (xacro's name spaces
  ``math.pi``, ``ns.prop`` and ``load_yaml``'s dicts ``props.mass``) with ``b`` a key that
  does not start with ``_``;
* calls of the functions of :data:`ALLOWED_FUNCTIONS` (and those the caller adds, such as
  ``load_yaml``), whatever name they are reached by, with positional and keyword
  arguments;
* calls of the string methods of :data:`STRING_METHODS` (``name.split('/')[0]``,
  ``'{}_link'.format(name)``, ``ns.replace('/', '')``), pure functions of strings.

Everything else is refused by name with :class:`XacroRefusal` (a call of another
function, any other attribute, lambdas, comprehensions, f-strings, ``:=``, ``*args``).
Results are bounded (:data:`MAX_ITEMS` items of a repeated sequence or a formatted
width, :data:`MAX_INT_BITS` bits of an integer power or shift, :data:`MAX_DEPTH` levels
of nesting), so an expression cannot exhaust the memory either.
"""

from __future__ import annotations

import ast
import builtins
import math
import operator
import re
import string
from collections.abc import Callable, Collection
from typing import Any

__all__ = ["ALLOWED_FUNCTIONS", "MAX_DEPTH", "MAX_INT_BITS", "MAX_ITEMS", "STRING_METHODS",
           "XacroRefusal", "evaluate"]

MAX_ITEMS = 1_000_000
"""Largest length of a repeated string or list, and largest ``%`` field width."""
MAX_INT_BITS = 100_000
"""Largest bit length of the result of an integer ``**`` or ``<<``."""
MAX_DEPTH = 100
"""Deepest nesting of an expression's syntax tree."""

_MATH_NAMES = ("sin", "cos", "tan", "asin", "acos", "atan", "atan2", "sqrt", "exp", "log",
               "log10", "pow", "fabs", "floor", "ceil", "radians", "degrees", "hypot", "fmod",
               "copysign", "trunc")
_BUILTIN_NAMES = ("abs", "min", "max", "round", "int", "float", "str", "bool", "len")
ALLOWED_FUNCTIONS: dict[Callable[..., Any], str] = {
    **{getattr(math, name): name for name in _MATH_NAMES},
    **{getattr(builtins, name): name for name in _BUILTIN_NAMES},
}
"""The functions an expression may call (object -> name): pure math on numbers and the
conversions; the allowed built-ins are also found by name in ``$(eval ...)``."""

STRING_METHODS = frozenset((
    "capitalize", "count", "endswith", "find", "format", "join", "lower", "lstrip",
    "replace", "rsplit", "rstrip", "split", "startswith", "strip", "title", "upper"))
"""Methods of a string an expression may call: each returns a value built from its
inputs (a result's size is checked: a ``replace`` or a ``format`` width cannot exceed
:data:`MAX_ITEMS`)."""

_BINARY: dict[type[ast.operator], Callable[[Any, Any], Any]] = {
    ast.Add: operator.add, ast.Sub: operator.sub, ast.Mult: operator.mul,
    ast.Div: operator.truediv, ast.FloorDiv: operator.floordiv, ast.Mod: operator.mod,
    ast.Pow: operator.pow, ast.LShift: operator.lshift, ast.RShift: operator.rshift,
    ast.BitOr: operator.or_, ast.BitXor: operator.xor, ast.BitAnd: operator.and_,
}
_UNARY: dict[type[ast.unaryop], Callable[[Any], Any]] = {
    ast.USub: operator.neg, ast.UAdd: operator.pos, ast.Not: operator.not_,
    ast.Invert: operator.invert,
}
_COMPARE: dict[type[ast.cmpop], Callable[[Any, Any], Any]] = {
    ast.Eq: operator.eq, ast.NotEq: operator.ne, ast.Lt: operator.lt, ast.LtE: operator.le,
    ast.Gt: operator.gt, ast.GtE: operator.ge, ast.In: lambda a, b: a in b,
    ast.NotIn: lambda a, b: a not in b, ast.Is: operator.is_, ast.IsNot: operator.is_not,
}
_CONSTANT_TYPES = (int, float, complex, str, bool, type(None))
_KEY_TYPES = (int, float, str, bool, type(None), slice, tuple)
_CONSTRUCTS = {  # the names of refused syntax, for the message
    "Lambda": "lambda", "ListComp": "a list comprehension", "SetComp": "a set comprehension",
    "DictComp": "a dict comprehension", "GeneratorExp": "a generator expression",
    "NamedExpr": "':=' (assignment)", "JoinedStr": "an f-string", "Starred": "'*' unpacking",
    "Await": "await", "Yield": "yield", "YieldFrom": "yield", "MatMult": "operator '@'",
}
_PERCENT_FIELD = re.compile(r"%(?:\([^)]*\))?[#0 +-]*(\*|\d+)?(?:\.(\*|\d+))?")


class XacroRefusal(Exception):
    """An expression uses a construct the safe evaluator does not allow.

    Attributes:
        expression: The expression's text.
        shown: The expression on one printable line, shortened to 60 characters.
        construct: What is refused, e.g. ``"call of '__import__'"``.
    """

    def __init__(self, expression: str, construct: str):
        self.expression = expression
        self.construct = construct
        self.shown = _shown(expression)
        super().__init__(f"xacro expression '{self.shown}': {construct} is not allowed")


def _shown(expression: str, width: int = 60) -> str:
    """The expression on one printable line, at most ``width`` characters."""
    text = " ".join(expression.split())
    text = "".join(c if c.isprintable() else repr(c)[1:-1] for c in text)
    return text if len(text) <= width else text[: width - 3] + "..."


def evaluate(
    expression: str,
    lookup: Callable[[str], Any],
    *,
    dotted: tuple[type, ...] = (),
    functions: Collection[Callable[..., Any]] = (),
) -> Any:
    """The value of a xacro expression, with Python's semantics for what is allowed.

    Args:
        expression: The text inside ``${...}`` or ``$(eval ...)``.
        lookup: Value of a name; raises ``KeyError`` for an unknown name.
        dotted: Dict types whose keys are read as attributes (``math.pi``, ``props.mass``).
        functions: Functions callable besides :data:`ALLOWED_FUNCTIONS`.

    Returns:
        The value (a number, string, bool, list...).

    Raises:
        XacroRefusal: for a construct that is not allowed, naming it.
        SyntaxError, NameError, TypeError, ValueError...: as Python's ``eval`` would.
    """
    text = expression.strip()
    try:
        tree = ast.parse(text, filename="<expression>", mode="eval")
    except (RecursionError, MemoryError):
        raise XacroRefusal(text, f"nesting deeper than {MAX_DEPTH} levels") from None
    _check_depth(tree, text)
    return _Evaluator(text, lookup, dotted, functions).visit(tree.body)


def _check_depth(tree: ast.AST, text: str) -> None:
    stack = [(tree, 0)]
    while stack:
        node, depth = stack.pop()
        if depth > MAX_DEPTH:
            raise XacroRefusal(text, f"nesting deeper than {MAX_DEPTH} levels")
        stack.extend((child, depth + 1) for child in ast.iter_child_nodes(node))


class _Evaluator:
    """Walks an expression's tree; one method per allowed kind of node."""

    def __init__(self, text: str, lookup: Callable[[str], Any], dotted: tuple[type, ...],
                 functions: Collection[Callable[..., Any]]):
        self.text = text
        self.lookup = lookup
        self.dotted = dotted
        self.functions = functions

    def refuse(self, construct: str) -> XacroRefusal:
        return XacroRefusal(self.text, construct)

    def visit(self, node: ast.AST) -> Any:
        method = getattr(self, f"visit_{type(node).__name__}", None)
        if method is None:
            kind = type(node).__name__
            raise self.refuse(_CONSTRUCTS.get(kind, f"the construct '{kind}'"))
        return method(node)

    def visit_Constant(self, node: ast.Constant) -> Any:
        if not isinstance(node.value, _CONSTANT_TYPES):
            raise self.refuse(f"the literal {type(node.value).__name__} {_shown(repr(node.value))}")
        return node.value

    def visit_Name(self, node: ast.Name) -> Any:
        if node.id.startswith("__"):
            raise self.refuse(f"name '{node.id}'")
        try:
            return self.lookup(node.id)
        except KeyError:
            if hasattr(builtins, node.id):  # exec, open, getattr...: Python would find it
                raise self.refuse(f"name '{node.id}'") from None
            raise NameError(f"name '{node.id}' is not defined") from None

    def visit_Attribute(self, node: ast.Attribute) -> Any:
        where = _shown(ast.unparse(node), 40)
        if node.attr.startswith("_"):
            raise self.refuse(f"attribute '{node.attr}' (in '{where}')")
        owner = self.visit(node.value)
        if isinstance(owner, str) and node.attr in STRING_METHODS:
            return getattr(owner, node.attr)
        if not isinstance(owner, self.dotted):
            raise self.refuse(f"attribute '{node.attr}' of a {type(owner).__name__} "
                              f"(in '{where}')")
        try:
            return owner[node.attr]
        except KeyError:
            raise NameError(f"name '{node.attr}' is not defined") from None

    def visit_Subscript(self, node: ast.Subscript) -> Any:
        owner = self.visit(node.value)
        if not isinstance(owner, (str, list, tuple, dict)):
            raise self.refuse(f"subscript of a {type(owner).__name__}")
        key = self.visit(node.slice)
        if not isinstance(key, _KEY_TYPES):
            raise self.refuse(f"subscript by a {type(key).__name__}")
        return owner[key]

    def visit_Slice(self, node: ast.Slice) -> slice:
        parts = [None if p is None else self.visit(p) for p in (node.lower, node.upper, node.step)]
        return slice(*parts)

    def visit_Call(self, node: ast.Call) -> Any:
        name = _shown(ast.unparse(node.func), 40)
        if isinstance(node.func, ast.Name) and node.func.id.startswith("__"):
            raise self.refuse(f"call of '{name}'")
        try:
            function = self.visit(node.func)
        except XacroRefusal as exc:
            if isinstance(node.func, ast.Name):
                raise self.refuse(f"call of '{name}'") from exc
            raise
        try:
            allowed = function in ALLOWED_FUNCTIONS or function in self.functions
        except TypeError:  # unhashable
            allowed = False
        method = _string_method(function)
        allowed = allowed or method is not None
        if not allowed:
            raise self.refuse(f"call of '{name}'")
        args = [self.visit(a) for a in node.args]
        kwargs = {}
        for keyword in node.keywords:
            if keyword.arg is None:
                raise self.refuse("'**' unpacking")
            kwargs[keyword.arg] = self.visit(keyword.value)
        if any(callable(a) for a in (*args, *kwargs.values())):
            raise self.refuse(f"a function as an argument of '{name}'")
        if method is not None:
            self._check_method_size(method, function.__self__, args, kwargs)
        return function(*args, **kwargs)

    def _check_method_size(self, method: str, owner: str, args: list[Any],
                           kwargs: dict[str, Any]) -> None:
        """Refuse a string method whose result would be too large to build."""
        values = [*args, *kwargs.values()]
        if method == "replace" and len(args) >= 2 and isinstance(args[0], str):
            new = args[1] if isinstance(args[1], str) else ""
            grows = (owner.count(args[0]) if args[0] else len(owner) + 1) * len(new)
            if len(owner) + grows > MAX_ITEMS:
                raise self.refuse(f"a string of more than {MAX_ITEMS} characters")
        elif method == "join" and args and isinstance(args[0], (str, list, tuple)):
            items = args[0]  # the separator between each two items, and the items
            if len(owner) * max(len(items) - 1, 0) + _weight(items) > MAX_ITEMS:
                raise self.refuse(f"a string of more than {MAX_ITEMS} characters")
        elif method == "format":
            fields = _format_fields(owner)
            if any("." in name or "[" in name for name, _ in fields):
                raise self.refuse("a format field that reads an attribute or an item")
            widths = [int(w) for _, spec in fields for w in re.findall(r"\d+", spec)]
            # each field, however often it repeats, is at most the largest value or width
            largest = max([*(_weight(v) for v in values), *widths, 0])
            if len(owner) + len(fields) * largest > MAX_ITEMS:
                raise self.refuse(f"a format of more than {MAX_ITEMS} characters")

    def visit_BinOp(self, node: ast.BinOp) -> Any:
        function = _BINARY.get(type(node.op))
        if function is None:
            raise self.refuse(_CONSTRUCTS.get(type(node.op).__name__, "this operator"))
        left, right = self.visit(node.left), self.visit(node.right)
        self._check_size(node.op, left, right)
        return function(left, right)

    def _check_size(self, op: ast.operator, left: Any, right: Any) -> None:
        """Refuse results too large to build (a repeated sequence, a power, a format)."""
        if isinstance(op, ast.Mult):
            for seq, times in ((left, right), (right, left)):
                if (isinstance(seq, (str, list, tuple)) and isinstance(times, int)
                        and _weight(seq) * times > MAX_ITEMS):
                    raise self.refuse(f"a sequence of more than {MAX_ITEMS} items")
        elif isinstance(op, ast.Add) and isinstance(left, (str, list, tuple)):
            if _weight(left) + _weight(right) > MAX_ITEMS:
                raise self.refuse(f"a sequence of more than {MAX_ITEMS} items")
        elif isinstance(op, ast.Pow) and _both_ints(left, right):
            if abs(left) > 1 and abs(left).bit_length() * right > MAX_INT_BITS:
                raise self.refuse(f"an integer of more than {MAX_INT_BITS} bits")
        elif isinstance(op, ast.LShift) and _both_ints(left, right):
            if left != 0 and abs(left).bit_length() + right > MAX_INT_BITS:
                raise self.refuse(f"an integer of more than {MAX_INT_BITS} bits")
        elif isinstance(op, ast.Mod) and isinstance(left, str):
            fields = _PERCENT_FIELD.findall(left.replace("%%", ""))
            if (any("*" in field or int(field or 0) > MAX_ITEMS for pair in fields
                    for field in pair) or len(left) + _weight(right) > MAX_ITEMS):
                raise self.refuse(f"a '%' format of more than {MAX_ITEMS} characters "
                                  "or of width '*'")

    def visit_UnaryOp(self, node: ast.UnaryOp) -> Any:
        return _UNARY[type(node.op)](self.visit(node.operand))

    def visit_BoolOp(self, node: ast.BoolOp) -> Any:
        value: Any = None
        for operand in node.values:
            value = self.visit(operand)
            if isinstance(node.op, ast.And) and not value:
                return value
            if isinstance(node.op, ast.Or) and value:
                return value
        return value

    def visit_Compare(self, node: ast.Compare) -> Any:
        left = self.visit(node.left)
        result: Any = True
        for op, comparator in zip(node.ops, node.comparators):
            right = self.visit(comparator)
            result = _COMPARE[type(op)](left, right)
            if not result:
                return result
            left = right
        return result

    def visit_IfExp(self, node: ast.IfExp) -> Any:
        return self.visit(node.body) if self.visit(node.test) else self.visit(node.orelse)

    def visit_List(self, node: ast.List) -> list[Any]:
        return [self.visit(e) for e in node.elts]

    def visit_Tuple(self, node: ast.Tuple) -> tuple[Any, ...]:
        return tuple(self.visit(e) for e in node.elts)

    def visit_Set(self, node: ast.Set) -> set[Any]:
        return {self.visit(e) for e in node.elts}

    def visit_Dict(self, node: ast.Dict) -> dict[Any, Any]:
        if any(k is None for k in node.keys):
            raise self.refuse("'**' unpacking")
        return {self.visit(k): self.visit(v) for k, v in zip(node.keys, node.values)}  # type: ignore[arg-type]


def _format_fields(text: str) -> list[tuple[str, str]]:
    """``(field name, format spec)`` of every replacement field of a format string.

    A field nested in a spec (``'{:{w}}'``, whose width an argument sets) is returned
    with the name ``"[nested]"``, refused as a field that reads an item.
    """
    out = []
    for _, name, spec, _ in string.Formatter().parse(text):
        if name is not None:
            out.append(("[nested]" if "{" in (spec or "") else name, spec or ""))
    return out


def _string_method(function: Any) -> str | None:
    """The name of an allowed method of a string bound to it, or None."""
    owner = getattr(function, "__self__", None)
    name = getattr(function, "__name__", None)
    if isinstance(owner, str) and name in STRING_METHODS:
        return name
    return None


def _both_ints(left: Any, right: Any) -> bool:
    return isinstance(left, int) and isinstance(right, int) and right > 0


def _weight(value: Any) -> int:
    """Items and characters in a value, counted up to just above :data:`MAX_ITEMS`."""
    total, stack = 0, [value]
    while stack and total <= MAX_ITEMS:
        item = stack.pop()
        total += len(item) if isinstance(item, str) else 1
        if isinstance(item, (list, tuple, set, frozenset)):
            stack.extend(item)
        elif isinstance(item, dict):
            stack.extend(item.keys())
            stack.extend(item.values())
    return total

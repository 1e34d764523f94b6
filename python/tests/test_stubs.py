"""The type stubs (alm/_alm.pyi) say what the compiled module has: every public name, class
member and parameter of one is in the other, and the package marks itself typed."""
import ast
import inspect
import os
import re
import unittest

import alm
import alm._alm as compiled

STUB = os.path.join(os.path.dirname(compiled.__file__), "_alm.pyi")
PYBIND_MEMBERS = {"__init__", "__getstate__", "__setstate__", "__copy__", "__deepcopy__"}


def stub_tree():
    with open(STUB) as f:
        return ast.parse(f.read())


def stub_params(fn):
    a = fn.args
    names = [x.arg for x in a.posonlyargs + a.args + a.kwonlyargs]
    if a.kwarg:
        names.append("**" + a.kwarg.arg)
    return [n for n in names if n != "self"]


def runtime_params(obj):
    # pybind11's signature line: "name(self: T, x: object, cutoff: float = 0.001, **kwargs) -> R"
    first = (obj.__doc__ or "").splitlines()[0]
    m = re.match(r"\w+\((.*)\) ->", first)
    if not m:
        return None
    out = []
    for part in re.split(r",\s*(?![^\[]*\])", m.group(1)):
        part = part.strip()
        if not part:
            continue
        name = part.split(":")[0].split("=")[0].strip()
        out.append(name if not part.startswith("**") else "**" + name.lstrip("*"))
    return [n for n in out if n != "self"]


class StubTest(unittest.TestCase):
    def test_every_public_name_is_stubbed_and_every_stub_exists(self):
        tree = stub_tree()
        stubbed = {n.name for n in tree.body if isinstance(n, (ast.ClassDef, ast.FunctionDef))}
        public = {n for n in dir(compiled) if not n.startswith("__")}
        self.assertEqual(stubbed, public)

    def test_members_and_parameters_match(self):
        for node in stub_tree().body:
            if not isinstance(node, (ast.ClassDef, ast.FunctionDef)):
                continue
            obj = getattr(compiled, node.name)
            if isinstance(node, ast.FunctionDef):
                self.assertEqual(stub_params(node), runtime_params(obj), node.name)
                continue
            if issubclass(obj, Exception):
                continue
            members = {n.name: n for n in node.body if isinstance(n, ast.FunctionDef)}
            members.update({n.target.id: None for n in node.body if isinstance(n, ast.AnnAssign)})
            runtime = {m for m in vars(obj) if not m.startswith("_") or m in PYBIND_MEMBERS}
            runtime -= {"__members__"}
            if issubclass(obj, (alm.Mode, alm.Gains)):
                runtime &= set(members) | {"name", "value", "__init__", "__getstate__", "__setstate__"}
                runtime -= {"__getstate__", "__setstate__"}
            elif "__init__" not in members:  # made by the library only (Step, Prediction, Context)
                runtime.discard("__init__")
            self.assertEqual(set(members), runtime, node.name)
            for name, fn in members.items():
                if fn is None or any(isinstance(d, ast.Name) and d.id == "property" for d in fn.decorator_list):
                    continue
                want = runtime_params(getattr(obj, name))
                if want is not None:
                    self.assertEqual(stub_params(fn), want, f"{node.name}.{name}")

    def test_the_python_parts_are_annotated_and_the_package_typed(self):
        self.assertTrue(os.path.exists(os.path.join(os.path.dirname(alm.__file__), "py.typed")))
        for fn in (alm.run, alm.load_run, alm.Strategy.step, alm.Strategy.configure, alm.Strategy.end_trial):
            sig = inspect.signature(fn)
            self.assertIsNot(sig.return_annotation, inspect.Signature.empty, fn.__qualname__)


if __name__ == "__main__":
    unittest.main()

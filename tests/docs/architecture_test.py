"""docs/architecture.md against the code: its module table names every library under lib/ with
the libraries it links directly (CMakeLists.txt's target_link_libraries), no file of a module
includes a header of a module outside what it uses (directly or through those), and every part of
the data-flow diagram, "Name (module)", is declared in a header of that module, with every module
in the diagram. It also checks that a planted error fails: a module table with one dependency
removed, and a diagram naming a part its module does not declare.

Usage: architecture_test.py [ROOT]   (the repository; by default the one holding this file)
"""
import os
import re
import sys

ROOT = sys.argv[1] if len(sys.argv) > 1 else os.path.dirname(os.path.dirname(
    os.path.dirname(os.path.abspath(__file__))))


def read(path):
    with open(os.path.join(ROOT, path), encoding="utf-8") as f:
        return f.read()


def doc_modules(text):
    """{module: set(used)} from the table after <!-- modules -->."""
    block = text.split("<!-- modules -->", 1)[1]
    out = {}
    for line in block.split("\n")[1:]:
        if not line.startswith("|"):
            if out:
                break
            continue
        cells = [c.strip().strip("`") for c in line.strip("|").split("|")]
        if cells[0] in ("module", "---") or set(cells[0]) <= set("-"):
            continue
        out[cells[0]] = {u.strip().strip("`") for u in cells[1].split(",")} - {"—", ""}
    return out


def cmake_modules(text):
    out = {}
    for m in re.finditer(r"target_link_libraries\(imaginav_(\w+)\s+([^)]*)\)", text):
        if m.group(1) == "tool":
            continue
        out[m.group(1)] = set(re.findall(r"\bimaginav_(\w+)\b", m.group(2)))
    return out


def closure(modules, m):
    seen, todo = set(), [m]
    while todo:
        for u in modules.get(todo.pop(), ()):
            if u not in seen:
                seen.add(u)
                todo.append(u)
    return seen


def include_errors(modules):
    errors = []
    for m in modules:
        allowed = closure(modules, m) | {m}
        folder = os.path.join(ROOT, "lib", m)
        for name in sorted(os.listdir(folder)):
            if not name.endswith((".h", ".cpp")):
                continue
            for i, line in enumerate(read(os.path.join("lib", m, name)).split("\n"), 1):
                inc = re.match(r'#include "(\w+)/', line)
                if inc and inc.group(1) in modules and inc.group(1) not in allowed:
                    errors.append(f"lib/{m}/{name}:{i} includes {inc.group(1)}/, which {m} "
                                  f"does not use (docs/architecture.md's module table)")
    return errors


def diagram_errors(text, modules):
    block = re.search(r"```mermaid\n(.*?)```", text, re.S)
    if not block:
        return ["docs/architecture.md: no mermaid data-flow diagram"]
    parts = re.findall(r'\["(\w+) \((\w+)\)"\]', block.group(1))
    errors, seen = [], set()
    for name, module in parts:
        seen.add(module)
        if module not in modules:
            errors.append(f"diagram: {name} ({module}): no module {module} under lib/")
            continue
        folder = os.path.join(ROOT, "lib", module)
        headers = "".join(read(os.path.join("lib", module, h)) for h in os.listdir(folder)
                          if h.endswith(".h"))
        if not re.search(r"(class|struct)\s+" + name + r"\b|\b" + name + r"\(", headers):
            errors.append(f"diagram: {name} is declared in no header of lib/{module}")
    for m in sorted(set(modules) - seen):
        errors.append(f"diagram: module {m} is not in the data-flow diagram")
    return errors


def check(doc, cmake):
    errors = []
    documented, linked = doc_modules(doc), cmake_modules(cmake)
    libs = {d for d in os.listdir(os.path.join(ROOT, "lib"))
            if os.path.isdir(os.path.join(ROOT, "lib", d))}
    for m in sorted(libs | set(documented) | set(linked)):
        if m not in documented:
            errors.append(f"module table: lib/{m} is missing")
        elif m not in linked or m not in libs:
            errors.append(f"module table: {m} is no library under lib/ in CMakeLists.txt")
        elif documented[m] != linked[m]:
            errors.append(f"module table: {m} uses {', '.join(sorted(documented[m])) or '—'}; "
                          f"CMakeLists.txt links {', '.join(sorted(linked[m])) or '—'}")
    if not errors:
        errors += include_errors(documented)
    return errors + diagram_errors(doc, libs)


def main():
    doc, cmake = read("docs/architecture.md"), read("CMakeLists.txt")
    errors = check(doc, cmake)
    for e in errors:
        print("architecture_test: " + e, file=sys.stderr)
    # A planted error must fail: a dependency dropped, a part its module does not declare.
    planted = [doc.replace("| sim | imagination, planning |", "| sim | imagination |", 1),
               doc.replace('["Episode (sim)"]', '["Episode (mapping)"]', 1)]
    for i, p in enumerate(planted):
        if p == doc or not check(p, cmake):
            errors.append(f"planted error {i + 1} passed")
            print(f"architecture_test: planted error {i + 1} passed the check", file=sys.stderr)
    print(f"architecture_test: {'failed' if errors else 'passed'}")
    return 1 if errors else 0


if __name__ == "__main__":
    sys.exit(main())

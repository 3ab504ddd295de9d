"""Writes FacetonWorkbench.ts, the Qt Linguist template of the workbench's strings.

This is what ``lupdate`` does for FreeCAD workbenches, for a machine without Qt's tools:
it collects every ``QT_TRANSLATE_NOOP(context, text)`` and ``translate(context, text)``
with literal arguments in FacetonWorkbench/gui/ and InitGui.py. Run with any Python 3:
``python3 resources/translations/update_ts.py``. Translate the .ts in Qt Linguist and
compile it with ``lrelease`` to ``FacetonWorkbench_<lang>.qm`` beside it.
"""

import ast
import os
from xml.sax.saxutils import escape

HERE = os.path.dirname(os.path.abspath(__file__))
REPO = os.path.dirname(os.path.dirname(HERE))
SOURCES = [os.path.join(REPO, "InitGui.py")] + sorted(
    os.path.join(REPO, "FacetonWorkbench", "gui", f)
    for f in os.listdir(os.path.join(REPO, "FacetonWorkbench", "gui")) if f.endswith(".py"))
FUNCS = {"QT_TRANSLATE_NOOP", "translate"}


def messages(path):
    tree = ast.parse(open(path, encoding="utf-8").read(), path)
    for node in ast.walk(tree):
        if not isinstance(node, ast.Call) or len(node.args) < 2:
            continue
        f = node.func
        name = f.id if isinstance(f, ast.Name) else f.attr if isinstance(f, ast.Attribute) else ""
        ctx, text = node.args[0], node.args[1]
        if name in FUNCS and isinstance(ctx, ast.Constant) and isinstance(text, ast.Constant) \
                and isinstance(ctx.value, str) and isinstance(text.value, str):
            yield ctx.value, text.value, os.path.relpath(path, HERE), node.lineno


def main():
    by_ctx = {}
    for src in SOURCES:
        for ctx, text, rel, line in messages(src):
            by_ctx.setdefault(ctx, {}).setdefault(text, (rel, line))
    out = ['<?xml version="1.0" encoding="utf-8"?>', "<!DOCTYPE TS>",
           '<TS version="2.1">']
    for ctx in sorted(by_ctx):
        out.append(f"<context>\n    <name>{escape(ctx)}</name>")
        for text, (rel, line) in sorted(by_ctx[ctx].items(), key=lambda kv: kv[1]):
            out.append(f'    <message>\n        <location filename="{escape(rel)}" line="{line}"/>'
                       f"\n        <source>{escape(text)}</source>"
                       '\n        <translation type="unfinished"></translation>\n    </message>')
        out.append("</context>")
    out.append("</TS>")
    path = os.path.join(HERE, "FacetonWorkbench.ts")
    with open(path, "w", encoding="utf-8") as f:
        f.write("\n".join(out) + "\n")
    n = sum(len(v) for v in by_ctx.values())
    print(f"{path}: {n} messages in {len(by_ctx)} contexts")


if __name__ == "__main__":
    main()

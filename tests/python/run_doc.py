"""Runs every ```python block of a Markdown page in order, in one namespace, in a fresh
temporary folder: the tutorial docs/python.md as written (ctest python_docs).

    run_doc.py PAGE.md
"""
import os
import re
import sys
import tempfile

page = os.path.abspath(sys.argv[1])
blocks = re.findall(r"^```python\n(.*?)^```", open(page).read(), flags=re.S | re.M)
if not blocks:
    sys.exit("%s has no python blocks" % page)
os.chdir(tempfile.mkdtemp(prefix="formica-doc-"))
namespace = {"__name__": "__main__"}
for i, code in enumerate(blocks, 1):
    print("--- block %d of %d" % (i, len(blocks)), flush=True)
    exec(compile(code, "%s, python block %d" % (page, i), "exec"), namespace)
print("%d blocks of %s ran" % (len(blocks), page))

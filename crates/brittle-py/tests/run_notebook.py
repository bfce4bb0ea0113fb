"""Execute a notebook headless, as a user's Jupyter would (nbclient, the
`python3` kernel of this environment): any cell that raises fails the run.

    python crates/brittle-py/tests/run_notebook.py examples/notebook.ipynb

Needs nbclient, nbformat, ipykernel and what the notebook imports
(matplotlib); `.ci/run` installs them into the wheel's virtual environment.
The notebook stays in the repository without outputs.
"""

import sys

import nbformat
from nbclient import NotebookClient

for path in sys.argv[1:]:
    nb = nbformat.read(path, as_version=4)
    NotebookClient(nb, timeout=900, kernel_name="python3").execute()
    cells = sum(c.cell_type == "code" for c in nb.cells)
    print(f"{path}: {cells} code cells executed")

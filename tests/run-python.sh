#!/bin/sh
# Run a Python test with the interpreter configure found (one that imports
# vtk); without one, report the whole file as skipped in TAP.
if [ -z "$PYTHON_VTK" ]; then
  echo "1..0 # SKIP no Python interpreter with vtk (apt-get install python3-vtk9)"
  exit 0
fi
exec "$PYTHON_VTK" "$@"

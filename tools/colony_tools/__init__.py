"""colony_tools: the Python tools of colony, as one package.

  data        what the tools read from a database and its result files
  plot        matplotlib without a display, and the panel counts of tools/figures
  study       the figures' view of the reproduction's sweeps, the paper's
              numbers and the theory's helpers every figure shares
  sphere      Fig. 2: the pictures of the colony and its profiles
  theta_dot   Fig. 3
  strain      Fig. 4
  zscores     the agreement of measurement and theory, per estimate of rho_dot/rho
  budget      the top half's rho_dot/rho from density and from velocity
  flat        the flat geometries
  report      the reproduction document (docs/reproduction.md)
  figures     the command line of tools/figures
  accuracy    tools/accuracy-report (docs/accuracy.md)
  scene_keys  tools/scene-keys (the key table of docs/scenes.md)

The commands in tools/ are entry scripts of a few lines: each puts its own
folder, tools/, on the module path once, with

    sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))

then imports its module and calls main(); it also turns off the bytecode
cache, so that running a tool leaves no __pycache__ in the source tree. The
same runs as `PYTHONDONTWRITEBYTECODE=1 PYTHONPATH=tools /usr/bin/python3 -m
colony_tools.figures ...` (likewise colony_tools.accuracy, colony_tools.scene_keys).
Debian's python3-matplotlib, python3-numpy and python3-h5py only.
"""
import os

# tools/, the folder that holds the package: the defaults' paths start there
TOOLS = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))

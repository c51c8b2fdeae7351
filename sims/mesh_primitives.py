"""``python sims/mesh_primitives.py [--rho RHO]``: the mesh-primitives table of docs/urdf.md."""

import sys

from uvms_pin.studies.mesh_primitives import main

if __name__ == "__main__":
    sys.exit(main())

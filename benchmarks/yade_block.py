"""The same bonded block in Yade (Debian's `yade` package), for comparison with smsdem's DEM core.

Yade is 3D: the disks become spheres of the same radii in the plane z = 0 with z translation and
in-plane-axis rotations blocked; bonds are Yade's cohesive frictional contacts (CohFrictMat with
moments), installed between the same pairs by a detection range of the same bond gap. The wedge is
left out (it touches a few hundred particles of 24,300). Run by dem_block.py --yade, or:

    yade -j THREADS -n -x benchmarks/yade_block.py BLOCK.npz STEPS OUT.json
"""

import json
import math
import sys
import time

import numpy as np
from yade import O, utils
from yade.wrapper import (
    Bo1_Sphere_Aabb, CohFrictMat, ForceResetter, Ig2_Sphere_Sphere_ScGeom6D, InsertionSortCollider,
    InteractionLoop, Ip2_CohFrictMat_CohFrictMat_CohFrictPhys, Law2_ScGeom6D_CohFrictPhys_CohesionMoment,
    NewtonIntegrator,
)

block, steps, out = sys.argv[1], int(sys.argv[2]), sys.argv[3]
data = np.load(block)
x, r, fixed, gap, dt = data["x"], data["r"], data["fixed"], float(data["bond_gap"]), float(data["dt"])
mat = O.materials.append(CohFrictMat(
    young=3.5e9, poisson=1.0, density=3050.0, frictionAngle=math.atan(0.5),
    normalCohesion=13.4e6, shearCohesion=9.8e6, isCohesive=True, momentRotationLaw=True,
))
for (xi, yi), ri, fi in zip(x, r, fixed):
    b = utils.sphere((float(xi), float(yi), 0.0), float(ri), material=mat)
    b.state.blockedDOFs = "xyzXYZ" if fi else "zXY"
    O.bodies.append(b)
factor = 1.0 + gap / (2.0 * float(r.min()))
aabb = Bo1_Sphere_Aabb(aabbEnlargeFactor=factor)
geom = Ig2_Sphere_Sphere_ScGeom6D(interactionDetectionFactor=factor)
O.engines = [
    ForceResetter(),
    InsertionSortCollider([aabb]),
    InteractionLoop([geom], [Ip2_CohFrictMat_CohFrictMat_CohFrictPhys(setCohesionNow=True)],
                    [Law2_ScGeom6D_CohFrictPhys_CohesionMoment(always_use_moment_law=True)]),
    NewtonIntegrator(damping=0.1),
]
O.dt = dt
O.step()  # installs the cohesive links within the bond gap
aabb.aabbEnlargeFactor = -1
geom.interactionDetectionFactor = -1
bonds = sum(1 for i in O.interactions if i.isReal and i.phys.cohesionBroken is False)
O.run(100, True)
t0 = time.perf_counter()
O.run(steps, True)
seconds = time.perf_counter() - t0
result = {"code": "yade " + O.version if hasattr(O, "version") else "yade", "threads": O.numThreads,
          "particles": len(O.bodies), "bonds": bonds, "steps": steps, "seconds": seconds,
          "particle_steps_per_second": len(O.bodies) * steps / seconds}
with open(out, "w") as f:
    json.dump(result, f, indent=2)
print(json.dumps(result))

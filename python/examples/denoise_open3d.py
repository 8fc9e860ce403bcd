"""Denoise an Open3D mesh with ASO and hand it back to Open3D.

    PYTHONPATH=build/python /usr/bin/python3 python/examples/denoise_open3d.py [OUT.ply]
"""
import sys

import open3d as o3d

import meshdenoise as md

# Any open3d.geometry.TriangleMesh; here a box with seeded noise of 0.3 x mean edge length.
box = o3d.geometry.TriangleMesh.create_box().subdivide_midpoint(number_of_iterations=4)
clean = md.from_open3d(box)
noisy = md.add_noise(clean.V, clean.F, level=0.3, seed=1)

result = md.denoise(noisy, clean.F, preset="cad")          # sharp edges: the cad preset
print(f"{result.iterations} iterations in {result.seconds:.2f} s; MSAE "
      f"{md.msae(noisy, clean.F, clean.V):.4f} -> {md.msae(result.V, clean.F, clean.V):.4f} rad^2")

denoised = md.to_open3d(result.V, clean.F)                  # with vertex normals, ready to show
if len(sys.argv) > 1:
    o3d.io.write_triangle_mesh(sys.argv[1], denoised)

"""What the ASO studies (scripts/huber-study.py, quadratic-study.py, sure-study.py) share: their
command line (--build, --data, --out) with the library imported from the build, and their
inputs, a shared pair or `add_noise` (normal direction, seed 1) of a shared clean mesh."""
import argparse, glob, os, sys

# The six organic shared clean meshes outside auto's held-out set that the smooth-regime studies
# (smooth-regime-study.py, smooth-regime-lambda-study.py) measure on.
SMOOTH_REGIME_MESHES = ["bear.off", "diplodocus.off", "mannequin-devil.off", "ChineseDragon-10kv.off",
                        "camel.off", "lion-head.off"]


def parse(out, extra=lambda ap: None):
    """The parsed arguments and the meshdenoise module of args.build; extra(ap) adds arguments."""
    ap = argparse.ArgumentParser()
    ap.add_argument('--build', default='build')
    ap.add_argument('--data', default='../shared/data')
    ap.add_argument('--out', default=out)
    extra(ap)
    args = ap.parse_args()
    sys.path.insert(0, os.path.join(args.build, 'python'))
    import meshdenoise as md
    return args, md


def _one(md, path):
    return md.read(glob.glob(path + '.*')[0])


def pair(md, data, name):
    """(noisy, clean) of the shared pair NAME."""
    d = os.path.join(data, 'pairs', name)
    return _one(md, d + '/noisy'), _one(md, d + '/clean')


def generated(md, data, mesh, level):
    """(noisy, clean): add_noise of the shared clean MESH at LEVEL, normal direction, seed 1."""
    clean = _one(md, os.path.join(data, 'clean', mesh))
    return md.Mesh(md.add_noise(clean.V, clean.F, level=float(level), seed=1), clean.F), clean


def load(md, data, spec):
    """(name, noisy, clean) of SPEC: pair:NAME (a shared pair) or MESH:LEVEL (generated)."""
    if spec.startswith('pair:'):
        return (spec[5:],) + pair(md, data, spec[5:])
    m, level = spec.split(':')
    return (f'{m}-{level}',) + generated(md, data, m, level)


def smooth_regime_inputs(md, data, levels):
    """(mesh, level, V0, F, noisy V) per SMOOTH_REGIME_MESHES x levels: `add_noise` along the
    normals, seed 1 (level 0: the clean mesh itself); V0, F as float and int32 arrays."""
    import numpy as np
    for name in SMOOTH_REGIME_MESHES:
        m = md.read(os.path.join(data, "clean", name))
        V0, F = np.asarray(m.V, float), np.asarray(m.F, np.int32)
        for level in levels:
            yield name, level, V0, F, (md.add_noise(V0, F, level=level, seed=1) if level > 0 else V0)


def vnormals(V, F):
    """Unit vertex normals of (V, F): the sum of the area-weighted face normals at each vertex."""
    import numpy as np
    fn = np.cross(V[F[:, 1]] - V[F[:, 0]], V[F[:, 2]] - V[F[:, 0]])
    vn = np.zeros_like(V)
    for k in range(3):
        np.add.at(vn, F[:, k], fn)
    return vn / np.maximum(np.linalg.norm(vn, axis=1, keepdims=True), 1e-300)

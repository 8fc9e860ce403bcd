"""What the ASO studies (scripts/huber-study.py, quadratic-study.py, sure-study.py) share: their
command line (--build, --data, --out) with the library imported from the build, and their
inputs, a shared pair or `add_noise` (normal direction, seed 1) of a shared clean mesh."""
import argparse, glob, os, sys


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

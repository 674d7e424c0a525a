# SPDX-License-Identifier: GPL-3.0-or-later
"""meshmrf: Markov random field labelling of meshes and graphs, from NumPy arrays.

V is a #V by 3 float array of vertex positions, F a #F by 3 (or #F by k)
integer array of 0-based vertex indices, as libigl, Open3D and trimesh use
them. Every function gives the results of the meshmrf tool for the same
input, options and seed; bad input raises meshmrf.Error (a ValueError) with
the tool's message. See docs/python.md; meshmrf.dask labels datasets.
"""

# NumPy is imported with the package rather than by the first call that
# returns an array, which would otherwise take a tenth of a second more.
import numpy as _numpy  # noqa: F401

from ._meshmrf import Error, Result, __version__, attribute, label, label_graph, read_mesh, segment

__all__ = ["Error", "Result", "__version__", "attribute", "label", "label_graph", "read_mesh", "segment",
           "write_labels"]


def write_labels(path, labels):
    """Writes labels (or regions, segments) one integer per line, as meshmrf label --labels does.

    labels: a #S integer array (Result.labels: -1 for an element without a site).
    """
    import numpy as np

    values = np.asarray(labels)
    if values.ndim != 1 or values.dtype.kind not in "iu":
        raise Error(f"{path}: expected a 1-D integer array of labels, got {values.dtype} of shape {values.shape}")
    with open(path, "w", encoding="ascii") as out:
        out.write("".join(f"{int(v)}\n" for v in values))

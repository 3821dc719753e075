"""Nau3D internal formats -> moderngl (components, dtype), and the numpy dtype they read back as."""
from __future__ import annotations

import numpy as np

_SUFFIX_DTYPES = {"": "f1", "8": "f1", "16": "nu2", "16F": "f2", "32F": "f4", "8I": "i1", "16I": "i2",
                  "32I": "i4", "8UI": "u1", "16UI": "u2", "32UI": "u4"}
_COMPONENTS = {"R": 1, "RG": 2, "RGBA": 4}
NUMPY_DTYPES = {"f1": np.uint8, "nu2": np.uint16, "f2": np.float16, "f4": np.float32, "i1": np.int8,
                "i2": np.int16, "i4": np.int32, "u1": np.uint8, "u2": np.uint16, "u4": np.uint32}


def colour_format(internal_format: str) -> tuple[int, str]:
    for prefix in ("RGBA", "RG", "R"):
        if internal_format.startswith(prefix):
            suffix = internal_format[len(prefix):]
            if suffix in _SUFFIX_DTYPES and not (prefix != "RGBA" and suffix == ""):
                return _COMPONENTS[prefix], _SUFFIX_DTYPES[suffix]
    raise ValueError(f"not a colour format: {internal_format}")


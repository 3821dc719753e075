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

# GL enums of what image and buffer valueofs report (and glBindImageTexture's formats)
ACCESS_GL = {"READ_ONLY": 0x88B8, "WRITE_ONLY": 0x88B9, "READ_WRITE": 0x88BA}
FORMAT_GL = {"R8": 0x8229, "R16": 0x822A, "R16F": 0x822D, "R32F": 0x822E, "R8I": 0x8231, "R8UI": 0x8232,
             "R16I": 0x8233, "R16UI": 0x8234, "R32I": 0x8235, "R32UI": 0x8236, "RG8": 0x822B, "RG16": 0x822C,
             "RG16F": 0x822F, "RG32F": 0x8230, "RG8I": 0x8237, "RG8UI": 0x8238, "RG16I": 0x8239, "RG16UI": 0x823A,
             "RG32I": 0x823B, "RG32UI": 0x823C, "RGBA": 0x8058, "RGBA8": 0x8058, "RGBA16": 0x805B,
             "RGBA16F": 0x881A, "RGBA32F": 0x8814, "RGBA8I": 0x8D8E, "RGBA8UI": 0x8D7C, "RGBA16I": 0x8D88,
             "RGBA16UI": 0x8D76, "RGBA32I": 0x8D82, "RGBA32UI": 0x8D70}
BUFFER_TYPE_GL = {"ATOMIC_COUNTER": 0x92C0, "SHADER_STORAGE": 0x90D2, "UNIFORM": 0x8A11}

#!/usr/bin/env python3
"""Writes the fuzz targets' seed inputs (docs/FUZZING.md) from the project's own files.

Usage: seeds.py SOURCE_DIR OUT_DIR [SPIRV_CACHE_DIR]

Each target's input is one or more files joined by the separator line of tests/fuzz/FuzzFiles.h.
A seed is a real file as it is, and, for files that include others, the same file with its includes
renamed to the names the target writes (main.toml's "a.toml", main.frag's "lib.glsl", <a.h>, the
model's "buffer.bin") followed by the included files, so the fuzzer starts from inputs that resolve.
"""
import hashlib
import pathlib
import re
import sys

SEP = b"\n#~~~\n"


def write(out: pathlib.Path, data: bytes) -> None:
    out.mkdir(parents=True, exist_ok=True)
    (out / hashlib.sha1(data).hexdigest()).write_bytes(data)


def graph_seeds(src: pathlib.Path, out: pathlib.Path) -> None:
    files = sorted((src / "assets/graphs").glob("*.toml")) + sorted((src / "tests/graph/data").glob("*.toml"))
    for f in files:
        text = f.read_bytes()
        write(out, text)
        names = re.findall(rb'include\s*=\s*"([^"]+)"', text)
        if names:
            target = f.parent / names[0].decode()
            if target.is_file():
                renamed = text.replace(b'"' + names[0] + b'"', b'"a.toml"', 1)
                write(out, renamed + SEP + target.read_bytes())


def gltf_seeds(src: pathlib.Path, out: pathlib.Path) -> None:
    for f in sorted((src / "assets/models").iterdir()):
        if f.suffix == ".glb":
            write(out, f.read_bytes())
        elif f.suffix == ".gltf":
            text = f.read_bytes()
            m = re.search(rb'"uri"\s*:\s*"([^"]+\.bin)"', text)
            if m and (f.parent / m.group(1).decode()).is_file():
                buffer = (f.parent / m.group(1).decode()).read_bytes()
                write(out, text.replace(m.group(1), b"buffer.bin") + SEP + buffer)
            else:
                write(out, text)


def shader_seeds(src: pathlib.Path, out: pathlib.Path) -> None:
    root = src / "shaders"
    targets = [b'"lib.glsl"', b"<a.h>", b"<sub/b.h>"]  # the parts' names, in order (ShaderIncludeFuzz.cpp)
    for f in sorted(root.rglob("*")):
        if f.suffix not in (".frag", ".vert", ".comp"):
            continue
        text = f.read_bytes()
        write(out, text)
        parts = [text]
        for name in dict.fromkeys(re.findall(rb'#include\s+"([^"]+)"', text)):
            if len(parts) > len(targets):
                break
            # As the compiler looks: beside the including file, then in the shaders folder.
            header = next((h for h in (f.parent / name.decode(), root / name.decode()) if h.is_file()), None)
            if header is None:
                continue
            parts[0] = parts[0].replace(b'"' + name + b'"', targets[len(parts) - 1])
            parts.append(header.read_bytes())
        if len(parts) > 1:
            write(out, SEP.join(parts))


def shader_pass_seeds(src: pathlib.Path, out: pathlib.Path) -> None:
    """The graphs with a shader-declared pass, their shader renamed to the target's pass.frag or
    pass.comp (parts: graph.toml, pass.frag, pass.comp, lib.h)."""
    for f in sorted((src / "assets/graphs").glob("*.toml")):
        text = f.read_bytes()
        m = re.search(rb'shader\s*=\s*"([^"]+\.(frag|comp))"', text)
        if not m:
            continue
        shader = src / "shaders" / m.group(1).decode()
        if not shader.is_file():
            continue
        renamed = text.replace(m.group(0), b'shader = "pass.' + m.group(2) + b'"', 1)
        parts = [renamed, shader.read_bytes()] if m.group(2) == b"frag" else [renamed, b"", shader.read_bytes()]
        write(out, SEP.join(parts))
    out.mkdir(parents=True, exist_ok=True)


def spirv_seeds(cache, out: pathlib.Path) -> None:
    if cache is not None and cache.is_dir():
        for f in sorted(cache.glob("*.spv"), key=lambda p: p.stat().st_size)[:16]:
            write(out, f.read_bytes())
    out.mkdir(parents=True, exist_ok=True)


def main() -> int:
    if len(sys.argv) < 3:
        print(__doc__, file=sys.stderr)
        return 2
    src, out = pathlib.Path(sys.argv[1]), pathlib.Path(sys.argv[2])
    graph_seeds(src, out / "graph")
    gltf_seeds(src, out / "gltf")
    shader_seeds(src, out / "shader_include")
    spirv_seeds(pathlib.Path(sys.argv[3]) if len(sys.argv) > 3 else None, out / "spirv_cache")
    shader_pass_seeds(src, out / "shader_pass")
    for t in ("graph", "gltf", "shader_include", "spirv_cache", "shader_pass"):
        print(f"seeds: {t}: {len(list((out / t).iterdir()))}")
    return 0


if __name__ == "__main__":
    sys.exit(main())

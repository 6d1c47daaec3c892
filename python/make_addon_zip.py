#!/usr/bin/env python3
"""Builds the installable Blender add-on: a zip holding snowfx_blender/ with
the binding vendored as snowfx_blender/snowfx/ and the plugin library as
snowfx_blender/lib/snowfx_snow.so (Edit > Preferences > Add-ons > Install...),
with the libraries the plugin opens from its own folder beside it
(snowfx_snow_vdb.so: the OpenVDB generators).

usage: make_addon_zip.py --plugin build/plugins/snowfx_snow.so
                         [--library build/plugins/snowfx_snow_vdb.so] --out build/blender/snowfx_blender.zip
Written to a temporary file and renamed: a zip that exists is complete."""
import argparse
import os
import sys
import zipfile

HERE = os.path.dirname(os.path.abspath(__file__))


def sources(package):
    root = os.path.join(HERE, package)
    for name in sorted(os.listdir(root)):
        if name.endswith(".py"):
            yield os.path.join(root, name), name


def main(argv):
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--plugin", required=True, help="the built plugin (snowfx_snow.so)")
    ap.add_argument("--library", action="append", default=[],
                    help="a library the plugin opens from its folder (repeatable)")
    ap.add_argument("--out", required=True, help="the zip to write")
    a = ap.parse_args(argv)
    for option, path in [("--plugin", a.plugin)] + [("--library", p) for p in a.library]:
        if not os.path.isfile(path):
            print("make_addon_zip: %s: no such file: %s" % (option, path), file=sys.stderr)
            return 3
    os.makedirs(os.path.dirname(os.path.abspath(a.out)), exist_ok=True)
    tmp = "%s.tmp%d" % (a.out, os.getpid())
    try:
        with zipfile.ZipFile(tmp, "w", zipfile.ZIP_DEFLATED) as z:
            for path, name in sources("snowfx_blender"):
                z.write(path, "snowfx_blender/" + name)
            for path, name in sources("snowfx"):
                z.write(path, "snowfx_blender/snowfx/" + name)
            z.write(a.plugin, "snowfx_blender/lib/snowfx_snow.so")
            for path in a.library:
                z.write(path, "snowfx_blender/lib/" + os.path.basename(path))
        os.replace(tmp, a.out)
    except OSError as e:
        if os.path.exists(tmp):
            os.remove(tmp)
        print("make_addon_zip: %s: cannot write: %s" % (a.out, e), file=sys.stderr)
        return 4
    print("wrote %s" % a.out)
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv[1:]))

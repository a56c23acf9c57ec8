"""xacro in: a robot description written in xacro (ROS's XML macro language) -> the URDF it expands to.

Vendors ship their robots as xacro only (Universal Robots, Franka, ROS-Industrial's ABB, FANUC and KUKA packages), and
ROS users open them as they are; `xacro` is ROS's own expander, published on PyPI, and runs without ROS but for one
thing: `$(find PKG)` asks ROS's package index. Here it asks the same PackageFinder that resolves package:// meshes
(ROS_PACKAGE_PATH, then the ancestors of the file: packages.py), so a package laid out as ROS lays it out expands and
draws without ROS installed.

A xacro file is a program (its ${...} expressions are Python, its includes read any file), so only files the operator
names are expanded: Pendant takes no xacro from a browser. xacro keeps its state in module globals, so expansions run
one at a time; each is cached by the modification times of every file it read (~0.05-0.3 s for a vendor arm, once).
"""

from __future__ import annotations

import os
import threading
import xml.dom.minidom
from collections.abc import Mapping
from pathlib import Path
from typing import Any

from .errors import RobotFileError, register
from .filestate import kept_per_file_state
from .packages import ENV, PackageFinder

SUFFIX = ".xacro"
URDF_SUFFIXES = (".urdf", SUFFIX)  # files read as URDF (a xacro expanded first)
SIDECAR_SUFFIX = ".pendant.yaml"  # <stem>.pendant.yaml beside a URDF or xacro file: its tip and xacro_args (urdf.py)

XACRO_TEMPLATES: dict[str, str] = {
    "xacro_unavailable": "xacro files need the 'xacro' package: pip install xacro",
    "xacro_error": "xacro could not expand this file: {reason}",
    "xacro_package": "$(find {package}): package '{package}' not found (searched {searched})",
    "xacro_arg": "xacro argument '{arg}' has no value where it is used (no default, or a default declared after "
    "that use, as launch files pass it); give it in {sidecar} ('xacro_args: {{{arg}: VALUE}}')",
}
register(XACRO_TEMPLATES)

_lock = threading.Lock()  # xacro's module state (file and macro stacks, the include list) is global
_finder: list[PackageFinder] = []  # the running expansion's package finder (set and read under _lock)
# (path, args, ROS_PACKAGE_PATH) -> (the files read and their stamps, the URDF)
_cache: dict[tuple[Path, tuple[tuple[str, str], ...], str], tuple[tuple[tuple[str, int, int], ...], bytes]] = {}


class _PackageMissing(LookupError):
    """$(find PKG) found no package PKG (raised through xacro, which wraps other errors in its own)."""


def is_urdf_source(source: str | os.PathLike[str] | None) -> bool:
    """Whether a robot's source file is read as URDF (.urdf, or .xacro expanded to URDF)."""
    return source is not None and os.fspath(source).lower().endswith(URDF_SUFFIXES)


def expand(path: str | os.PathLike[str], args: Mapping[str, str] | None = None) -> bytes:
    """The URDF (UTF-8 XML) the xacro file at path expands to; args: values of its xacro:arg's (name -> value, as
    `xacro FILE name:=value` takes them; the others keep their defaults). A URDF's sidecar gives them (urdf.py).

    Raises RobotFileError naming the file: the xacro package missing, a package $(find) cannot find, an argument
    without a default, or xacro's own complaint (malformed XML, an undefined macro or property, a missing include)."""
    p = Path(path).resolve()
    mappings = dict(args or {})
    key = (p, tuple(sorted(mappings.items())), os.environ.get(ENV, ""))  # $(find) reads ROS_PACKAGE_PATH
    with _lock:
        hit = _cache.get(key)
        if hit is not None and all(_stamp(f) == (f, m, s) for f, m, s in hit[0]):
            return hit[1]
        text, read = _run_xacro(p, Path(path), mappings)
        _cache[key] = (tuple(_stamp(f) for f in read), text)
        return text


def _stamp(file: str) -> tuple[str, int, int]:
    try:
        st = os.stat(file)
    except OSError:
        return (file, -1, -1)
    return (file, st.st_mtime_ns, st.st_size)


def _run_xacro(p: Path, given: Path, mappings: dict[str, str]) -> tuple[bytes, list[str]]:
    """(URDF bytes, the files xacro read) for the xacro file p; errors name `given`, the path as the user wrote it."""
    try:
        import xacro
        import xacro.substitution_args as substitution
    except ModuleNotFoundError:
        raise RobotFileError("xacro_unavailable", {}, file=str(given)) from None
    if substitution._eval_find is not _find_package:  # xacro's one ROS lookup, answered by our finder
        substitution._eval_find = _find_package
    finder = PackageFinder(p)
    _finder.append(finder)
    try:
        doc: xml.dom.minidom.Document = xacro.process_file(str(p), mappings=mappings, verbosity=0)
    except Exception as e:  # xacro raises its XacroException (wrapping the cause) and plain ones (expat, OSError)
        raise _error(e, given, finder, substitution.ArgException) from None
    finally:
        _finder.pop()
    read = [str(p), *dict.fromkeys(os.path.abspath(f) for f in xacro.all_includes)]
    return doc.toxml(encoding="utf-8"), read


def _error(e: Exception, given: Path, finder: PackageFinder, arg_error: type[Exception]) -> RobotFileError:
    missing = _cause(e, _PackageMissing)
    if missing is not None:
        params = {"package": str(missing), "searched": finder.searched()}
        return RobotFileError("xacro_package", params, file=str(given))
    arg = _cause(e, arg_error)
    if arg is not None:
        params = {"arg": str(arg.args[0]) if arg.args else "?", "sidecar": given.with_suffix(SIDECAR_SUFFIX).name}
        return RobotFileError("xacro_arg", params, file=str(given))
    return RobotFileError("xacro_error", {"reason": " ".join(str(e).split()) or type(e).__name__}, file=str(given))


def _find_package(name: str) -> str:
    """$(find name): the package's folder, by the expansion's PackageFinder."""
    found = _finder[-1].package(name)
    if found is None:
        raise _PackageMissing(name)
    return str(found)


def _cause(e: BaseException, kind: type[Any]) -> Any:
    """The first exception of type kind in e's chain (xacro wraps errors in XacroException(exc=...))."""
    seen: set[int] = set()
    cur: BaseException | None = e
    while cur is not None and id(cur) not in seen:
        if isinstance(cur, kind):
            return cur
        seen.add(id(cur))
        inner = getattr(cur, "exc", None)
        cur = inner if isinstance(inner, BaseException) else (cur.__cause__ or cur.__context__)
    return None


@kept_per_file_state
def defines_a_robot(path: str, size: int) -> bool:
    """Whether a xacro file does something at its top level besides defining macros and properties, declaring
    arguments and including files: a robot (ur5.xacro calls the arm's macro), not one of the macro files it includes
    (ur_macro.xacro), which expand to an empty <robot>. Read, not expanded; called with the path alone, and read again
    only when the file changed (filestate: 46 xacro files of ROS-Industrial's fanuc and universal_robot repositories
    take 55 ms to read, 2026-12-18)."""
    try:
        with open(path, "rb") as f:
            root = xml.dom.minidom.parse(f).documentElement
    except Exception:  # an unreadable or malformed file is listed, so that its error is shown
        return True
    quiet = {"xacro:macro", "xacro:property", "xacro:arg", "xacro:include", "material"}
    return root is None or any(
        isinstance(el, xml.dom.minidom.Element) and el.tagName not in quiet for el in root.childNodes
    )

"""The Python message classes that lcm-gen generates at build time.

CMake runs `lcm-gen --python` over lcmtypes/*.lcm into <build>/python/hbf/
(never into the source tree). The generated code needs only the standard
library (struct, io), not the lcm module, which Debian does not package.
"""

import importlib.util
import io
import os
import struct
import sys

_ROOT = os.path.normpath(os.path.join(os.path.dirname(__file__), "..", ".."))

# The authentication trailer of a message of an authenticated run
# (docs/protocol.md, "Authentication trailer"): 36 bytes after the message,
# starting with this magic. Read past, never verified here.
AUTH_TRAILER_BYTES = 36
AUTH_MAGIC = b"HBA1"


class MessageTypes:
    """The generated classes of one build folder, by fingerprint."""

    def __init__(self, classes):
        """`classes`: the generated message classes (each has
        _get_packed_fingerprint() and decode())."""
        self._by_fingerprint = {}
        self._by_name = {}
        for cls in classes:
            self._by_fingerprint[cls._get_packed_fingerprint()] = cls
            self._by_name[cls.__name__] = cls

    def names(self):
        """The type names, sorted."""
        return sorted(self._by_name)

    def by_name(self, name):
        """The class of type `name` (e.g. "final_action_t"); KeyError
        naming the known ones otherwise."""
        try:
            return self._by_name[name]
        except KeyError:
            raise KeyError("no message type %r; known: %s"
                           % (name, ", ".join(self.names()))) from None

    def for_data(self, data):
        """The class whose fingerprint starts `data`, or None."""
        return self._by_fingerprint.get(bytes(data[:8]))

    def decode(self, data):
        """Decodes one message payload. Returns None for an unknown
        fingerprint; raises ValueError naming the type when the payload of a
        known type does not decode whole (cut short, bad lengths, bytes
        left over). A message followed by an authentication trailer (a log
        of an authenticated run) decodes; the trailer is not verified
        (hbf-arbiter-offline --key-file verifies a log)."""
        cls = self.for_data(data)
        if cls is None:
            return None
        buf = io.BytesIO(data)
        try:
            message = cls.decode(buf)
        except (struct.error, ValueError, MemoryError, OverflowError) as e:
            raise ValueError("cannot decode %d bytes as %s: %s"
                             % (len(data), cls.__name__, e)) from None
        end = buf.tell()
        if (len(data) - end == AUTH_TRAILER_BYTES
                and bytes(data[end:end + 4]) == AUTH_MAGIC):
            return message
        if buf.tell() != len(data):
            raise ValueError("%s takes %d of %d bytes: %d bytes left over"
                             % (cls.__name__, buf.tell(), len(data),
                                len(data) - buf.tell()))
        return message


def default_types_dir():
    """Where the generated package `hbf` lies: $HBF_PYTHON_TYPES, else
    $HBF_BUILD_DIR/python, else <repository>/build/python."""
    if os.environ.get("HBF_PYTHON_TYPES"):
        return os.environ["HBF_PYTHON_TYPES"]
    build = os.environ.get("HBF_BUILD_DIR", os.path.join(_ROOT, "build"))
    return os.path.join(build, "python")


def load_types(types_dir=None):
    """Loads every generated class from `types_dir`/hbf/*.py (default:
    default_types_dir()). Raises FileNotFoundError saying how to make them
    when the folder holds none."""
    types_dir = types_dir or default_types_dir()
    package = os.path.join(types_dir, "hbf")
    files = sorted(f for f in os.listdir(package) if f.endswith("_t.py")) \
        if os.path.isdir(package) else []
    if not files:
        raise FileNotFoundError(
            "no generated Python message types in %s: build hbf (cmake runs "
            "lcm-gen --python into <build>/python) or set HBF_BUILD_DIR"
            % package)
    classes = []
    for f in files:
        name = f[:-3]
        module_name = "hbf_log._generated.%s" % name
        spec = importlib.util.spec_from_file_location(
            module_name, os.path.join(package, f))
        module = importlib.util.module_from_spec(spec)
        sys.modules[module_name] = module
        spec.loader.exec_module(module)
        classes.append(getattr(module, name))
    return MessageTypes(classes)

"""Reads hbf's LCM logs (run.lcmlog) in plain Python, without the lcm module.

    import hbf_log
    for event in hbf_log.read("runs/<run>/run.lcmlog"):
        print(event.channel, event.timestamp_us, event.message)

`read` yields LogEvent tuples in file order; `message` is the decoded
object of the Python class that `lcm-gen --python` generated at build time
(<build>/python/hbf/, found by hbf_log.message_types), matched by the
type's fingerprint; None for a payload of a type hbf does not know (foreign
traffic). A truncated or corrupt log raises LogFormatError naming the file
and the byte offset (docs/running.md, "The logs in Python").
"""

from .log_file import LogFormatError, RawEvent, read_raw
from .message_types import MessageTypes, load_types
from .reader import LogEvent, count_channels, read

__all__ = ["LogEvent", "LogFormatError", "MessageTypes", "RawEvent",
           "count_channels", "load_types", "read", "read_raw"]

"""The LCM log file format, event by event (LCM's documented format).

Each event: sync word 0xEDA1DA01, int64 event number, int64 timestamp
(microseconds since the epoch), int32 channel length, int32 data length,
the channel name, the data; all big endian.
"""

import collections
import struct

SYNC_WORD = 0xEDA1DA01
_HEADER = struct.Struct(">Iqqii")
# LCM's own limits are far above any hbf message; these only refuse
# garbage lengths before they are read.
MAX_CHANNEL_BYTES = 256
MAX_DATA_BYTES = 1 << 30

RawEvent = collections.namedtuple(
    "RawEvent", ["offset", "event_number", "timestamp_us", "channel", "data"])
RawEvent.__doc__ = """One event of an LCM log: its byte offset in the file,
event number, timestamp (µs since the epoch), channel (str) and data
(bytes, undecoded)."""


class LogFormatError(ValueError):
    """The file is not a whole LCM log: the message names the file, the byte
    offset where the trouble starts and what was found there."""


def read_raw(path, allow_cut=False):
    """Yields the RawEvent of every event of the LCM log at `path`, in file
    order. Raises LogFormatError naming the offset for a bad sync word, a
    negative or absurd length, or an event cut off by the end of the file;
    with `allow_cut`, a cut last event ends the iteration quietly instead
    (a log whose logger died), a bad sync word still raises. Raises OSError
    when the file cannot be opened."""
    with open(path, "rb") as f:
        offset = 0
        while True:
            header = f.read(_HEADER.size)
            if not header:
                return
            if len(header) < _HEADER.size:
                if allow_cut:
                    return
                raise LogFormatError(
                    "%s: truncated event header at offset %d (%d of %d bytes "
                    "before the end of the file)"
                    % (path, offset, len(header), _HEADER.size))
            sync, number, timestamp, channel_len, data_len = \
                _HEADER.unpack(header)
            if sync != SYNC_WORD:
                raise LogFormatError(
                    "%s: no LCM sync word at offset %d (found 0x%08X, "
                    "expected 0x%08X): not an LCM log, or corrupt here"
                    % (path, offset, sync, SYNC_WORD))
            if channel_len <= 0 or channel_len > MAX_CHANNEL_BYTES:
                raise LogFormatError(
                    "%s: event at offset %d: channel length %d is outside "
                    "1 .. %d" % (path, offset, channel_len, MAX_CHANNEL_BYTES))
            if data_len < 0 or data_len > MAX_DATA_BYTES:
                raise LogFormatError(
                    "%s: event at offset %d: data length %d is outside "
                    "0 .. %d bytes"
                    % (path, offset, data_len, MAX_DATA_BYTES))
            body = f.read(channel_len + data_len)
            if len(body) < channel_len + data_len:
                if allow_cut:
                    return
                raise LogFormatError(
                    "%s: truncated event at offset %d: it needs %d bytes of "
                    "channel and data, the file has %d left"
                    % (path, offset, channel_len + data_len, len(body)))
            try:
                channel = body[:channel_len].decode("ascii")
            except UnicodeDecodeError:
                raise LogFormatError(
                    "%s: event at offset %d: the channel name is not ASCII"
                    % (path, offset)) from None
            yield RawEvent(offset, number, timestamp, channel,
                           body[channel_len:])
            offset += _HEADER.size + channel_len + data_len

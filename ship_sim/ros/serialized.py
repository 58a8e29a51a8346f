"""Messages serialised once by rclpy whose numeric arrays are then rewritten in place.

A marker of a few thousand points costs rclpy ~1.3 us per ``Point`` and ``ColorRGBA`` to
convert from Python objects (the sea window: ~17 ms per message, at 2 Hz a twentieth of a core
per ship).  The sea and hull markers keep their layout from one message to the next (same
frame, same number of corners); only the stamp, the point coordinates and the colours change.
So :class:`SerializedMessage` serialises a template message once
(``rclpy.serialization.serialize_message``: the middleware's own CDR), finds each numeric
block in the bytes by a random sentinel written into the template, and afterwards overwrites
those blocks with numpy; :meth:`SerializedMessage.data` is what ``Publisher.publish`` sends
as a serialised message (``publish_raw``).  Nothing here encodes CDR: a block that is not
found exactly once, in the machine's byte order, is refused when the template is made, and the
caller publishes message objects instead.
"""
from __future__ import annotations

from typing import Any, Callable, Mapping

import numpy as np
from rclpy.serialization import serialize_message

#: Seed of the sentinels (any fixed value: a block of random numbers occurs once).
SENTINEL_SEED = 20261223


def _sentinel(rng: np.random.Generator, shape: tuple, dtype: np.dtype) -> np.ndarray:
    """Random values of ``dtype`` (field by field for a record such as a stamp)."""
    values = np.empty(shape, dtype=dtype)
    if dtype.names:
        for field in dtype.names:
            values[field] = _sentinel(rng, shape, dtype[field])
    elif dtype.kind == 'f':
        values[...] = rng.uniform(1.0, 2.0, size=shape)
    else:                               # an integer field: positive, within any width
        values[...] = rng.integers(1, 2 ** (8 * dtype.itemsize - 2), size=shape)
    return values


class SerializedMessage:
    """The CDR bytes of one message, with named numeric blocks writable as numpy arrays."""

    def __init__(self, build: Callable[[Mapping[str, np.ndarray]], Any],
                 blocks: Mapping[str, tuple]) -> None:
        """``blocks``: name -> (shape, dtype) of each array the message holds contiguously;
        ``build(arrays)`` returns the message holding those arrays (filled with sentinels).

        Raises ValueError when a block cannot be located exactly once in the bytes.
        """
        rng = np.random.default_rng(SENTINEL_SEED)
        sentinels = {name: _sentinel(rng, shape, np.dtype(dtype))
                     for name, (shape, dtype) in blocks.items()}
        self._data = bytearray(serialize_message(build(sentinels)))
        raw = bytes(self._data)
        self._blocks = {}
        for name, values in sentinels.items():
            pattern = values.tobytes()
            offset = raw.find(pattern)
            if offset < 0 or raw.find(pattern, offset + 1) >= 0:
                raise ValueError(f'the serialised message holds block {name!r} '
                                 f'{"more than once" if offset >= 0 else "nowhere"}; '
                                 'expected it once, contiguous, in native byte order.')
            self._blocks[name] = np.frombuffer(self._data, dtype=values.dtype,
                                               count=values.size,
                                               offset=offset).reshape(values.shape)

    def write(self, name: str, values: Any) -> None:
        """Overwrite block ``name`` with ``values`` (cast to its dtype, its shape)."""
        self._blocks[name][...] = values

    def data(self) -> bytes:
        """The serialised message as it stands (a copy: later writes do not change it)."""
        return bytes(self._data)

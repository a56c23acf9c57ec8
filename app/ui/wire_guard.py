"""What a browser sends is untrusted: a guard between the websocket and viser's message handlers.

viser decodes every frame a browser sends with `Message.deserialize` in one consumer task per connection and hands it
to its handlers unchecked. Without this guard:
- a frame that does not decode (not msgpack, an unknown "type", a missing or unknown field, a text frame) raises in
  that task and ends the whole connection;
- fields are not type-checked: a GuiUpdateMessage whose uuid is a list, or a TransformControlsUpdateMessage whose
  position holds NaN or a string, reaches the handlers (and the panels' callbacks) as sent;
- a GuiUpdateMessage may set any property of a widget, not just its value (viser's browser only ever sends
  `{"value": ...}`): a browser could widen a slider's min/max or a dropdown's options on the server and so step round
  every check a panel makes against them.

install() replaces viser's per-connection consumer (`viser.infra._infra._message_consumer`, looked up each time a
connection opens) with one that checks each message against its dataclass annotations, keeps only the "value" of a GUI
update (a scalar, a string up to MAX_TEXT characters, or a short tuple of numbers), drops anything else with a note on
stderr, and carries on. The panels still check every value for their own ranges and options (panels/base.py).
"""

from __future__ import annotations

import dataclasses
import functools
import math
import sys
import threading
import typing
from collections.abc import Callable
from typing import Any, cast

import websockets
from viser import _messages
from viser.infra import _infra
from viser.infra._messages import Message

MAX_TEXT = 100_000  # characters in a GUI string value (a robot file typed into a text area is a few kB)
MAX_TUPLE = 16  # elements of a GUI tuple value (vectors, colours, multi-sliders)
MAX_NOTES = 20  # dropped messages reported on stderr per process (then one line every 1000)

_lock = threading.Lock()
_installed = False
dropped = 0  # messages dropped since start (for tests and the load benchmark)


class Refused(ValueError):
    """A browser message that does not fit its type."""


def install() -> None:
    """Put the guard in front of every viser connection opened from now on (idempotent)."""
    global _installed
    with _lock:
        if _installed:
            return
        _infra._message_consumer = _guarded_consumer
        _installed = True


async def _guarded_consumer(
    websocket: Any, handle_message: Callable[[Message], None], message_class: type[Message]
) -> None:
    """viser's consumer loop, dropping what does not decode or check instead of ending the connection."""
    while True:
        raw = await websocket.recv()  # ConnectionClosed ends the loop, as in viser's own consumer
        try:
            message = checked(raw, message_class)
        except websockets.ConnectionClosed:
            raise
        except Exception as e:  # anything a malformed frame raises while decoding or checking
            _note(e)
            continue
        handle_message(message)


def checked(raw: object, message_class: type[Message] = _messages.Message) -> Message:
    """The message a frame holds, checked against its annotations; raises (Refused or a decoding error) otherwise."""
    if not isinstance(raw, bytes):
        raise Refused(f"a text frame ({type(raw).__name__}); viser speaks binary msgpack")
    message = message_class.deserialize(raw)
    hints = _hints(type(message))
    for f in dataclasses.fields(cast(Any, message)):
        if f.name in hints:
            _check(getattr(message, f.name), hints[f.name], f"{type(message).__name__}.{f.name}")
    if isinstance(message, _messages.GuiUpdateMessage):
        message = _gui_update(message)
    return message


def _gui_update(message: _messages.GuiUpdateMessage) -> _messages.GuiUpdateMessage:
    """Only the widget's value, and only a plain one."""
    if set(message.updates) != {"value"}:
        raise Refused(f"GuiUpdateMessage may only set 'value', got {sorted(map(str, message.updates))[:5]}")
    value = message.updates["value"]
    where = "GuiUpdateMessage.updates.value"
    if isinstance(value, str):
        if len(value) > MAX_TEXT:
            raise Refused(f"{where}: a string of {len(value)} characters (at most {MAX_TEXT})")
    elif isinstance(value, (list, tuple)):
        if len(value) > MAX_TUPLE:
            raise Refused(f"{where}: {len(value)} elements (at most {MAX_TUPLE})")
        for v in value:
            _number(v, where)
    elif isinstance(value, (int, float)):  # bool is an int
        _number(value, where)
    elif value is not None:  # None: a button group cleared
        raise Refused(f"{where}: a {type(value).__name__}")
    return message


@functools.cache
def _hints(cls: type) -> dict[str, Any]:
    try:
        return typing.get_type_hints(cls)
    except Exception:  # an annotation that does not resolve: nothing to check against
        return {}


def _number(v: object, where: str) -> None:
    if isinstance(v, bool):
        return
    if not isinstance(v, (int, float)) or not math.isfinite(v):
        raise Refused(f"{where}: {v!r:.40} is not a finite number")


def _check(value: object, hint: Any, where: str) -> None:
    """value against an annotation of viser's messages (str, int, float, bool, bytes, Optional, Literal, Tuple,
    Dict; anything else passes)."""
    origin, args = typing.get_origin(hint), typing.get_args(hint)
    if hint is Any or origin is typing.ClassVar:
        return
    if origin is typing.Union:
        if value is None and type(None) in args:
            return
        errors = []
        for a in args:
            if a is type(None):
                continue
            try:
                _check(value, a, where)
                return
            except Refused as e:
                errors.append(str(e))
        raise Refused(errors[0] if errors else f"{where}: {value!r:.40}")
    if origin is typing.Literal:
        if value not in args:
            raise Refused(f"{where}: {value!r:.40} is not one of {args}")
        return
    if origin is tuple:
        if not isinstance(value, (tuple, list)):
            raise Refused(f"{where}: a {type(value).__name__}, not a tuple")
        if len(args) == 2 and args[1] is Ellipsis:
            for v in value:
                _check(v, args[0], where)
        elif args:
            if len(value) != len(args):
                raise Refused(f"{where}: {len(value)} elements, not {len(args)}")
            for v, a in zip(value, args):
                _check(v, a, where)
        return
    if origin is dict or hint is dict:
        if not isinstance(value, dict) or not all(isinstance(k, str) for k in value):
            raise Refused(f"{where}: a {type(value).__name__}, not a mapping of names")
        return
    if hint is float:
        _number(value, where)
        if isinstance(value, bool):
            raise Refused(f"{where}: a bool, not a number")
        return
    if hint is int:  # a JavaScript number may arrive as an integral float
        ok = isinstance(value, int) or (isinstance(value, float) and value.is_integer())
        if isinstance(value, bool) or not ok:
            raise Refused(f"{where}: {value!r:.40} is not an integer")
        return
    if hint in (str, bytes, bool):
        if not isinstance(value, hint):
            raise Refused(f"{where}: a {type(value).__name__}, not {hint.__name__}")
        return


def _note(e: BaseException) -> None:
    global dropped
    with _lock:
        dropped += 1
        n = dropped
    if n <= MAX_NOTES or n % 1000 == 0:
        print(
            f"pendant: dropped a malformed browser message ({n} so far): {type(e).__name__}: {e}"[:300], file=sys.stderr
        )

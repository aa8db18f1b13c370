"""Builds request messages from Python values and reads arrays back.

Fields are set by their proto names; an unknown name is a TypeError naming
it, before anything is sent. Enum fields take the number or the value's name,
with or without the enum's prefix and in any case ("adam",
"ALGORITHM_ADAM"). Message fields take the message or a dict of its fields;
repeated fields take a sequence.
"""

from collections.abc import Mapping

import numpy as np
from google.protobuf import descriptor
from google.protobuf import message as pb_message

from roboemu.v1 import types_pb2


def fill(message, values, where):
    """Sets message's fields from the mapping values (field name -> value).

    where prefixes every error message ("start_job", "simulate_sensors").
    """
    fields = message.DESCRIPTOR.fields_by_name
    for name, value in values.items():
        field = fields.get(name)
        if field is None:
            raise TypeError(f"{where}: no field {name!r} in "
                            f"{message.DESCRIPTOR.name}")
        assign(message, name, value, f"{where}: {name}")
    return message


def assign(message, name, value, where):
    """Sets the field `name` of message to value (see the module doc)."""
    field = message.DESCRIPTOR.fields_by_name[name]
    if field.label == descriptor.FieldDescriptor.LABEL_REPEATED:
        if isinstance(value, (str, bytes, Mapping)):
            raise TypeError(f"{where}: expected a sequence, got "
                            f"{type(value).__name__}")
        target = getattr(message, name)
        del target[:]
        for i, item in enumerate(value):
            if field.message_type is not None:
                _merge(target.add(), field.message_type, item,
                       f"{where}[{i}]")
            else:
                target.append(_scalar(field, item, f"{where}[{i}]"))
    elif field.message_type is not None:
        sub = getattr(message, name)
        sub.Clear()
        sub.SetInParent()
        _merge(sub, field.message_type, value, where)
    else:
        value = _scalar(field, value, where)
        try:
            setattr(message, name, value)
        except (TypeError, ValueError) as error:
            raise type(error)(f"{where}: {error}") from None


def enum_value(enum_type, value, where):
    """The number of an enum value given by number or (short) name."""
    if isinstance(value, str):
        prefix = enum_type.values_by_number[0].name[:-len("UNSPECIFIED")]
        key = value.upper()
        found = (enum_type.values_by_name.get(key) or
                 enum_type.values_by_name.get(prefix + key))
        if found is None:
            names = [v.name[len(prefix):].lower() for v in enum_type.values
                     if v.number != 0]
            raise ValueError(f"{where}: {value!r} is not a value of "
                             f"{enum_type.name} ({', '.join(names)})")
        return found.number
    if isinstance(value, bool) or not isinstance(value, (int, np.integer)):
        raise TypeError(f"{where}: expected a {enum_type.name} name or "
                        f"number, got {type(value).__name__}")
    return int(value)


def _merge(target, message_type, value, where):
    if isinstance(value, pb_message.Message):
        if value.DESCRIPTOR is not message_type:
            raise TypeError(f"{where}: expected a {message_type.name}, got a "
                            f"{value.DESCRIPTOR.name}")
        target.CopyFrom(value)
    elif isinstance(value, Mapping):
        fill(target, value, where)
    else:
        raise TypeError(f"{where}: expected a {message_type.name} or a "
                        f"dict, got {type(value).__name__}")


def _scalar(field, value, where):
    if field.enum_type is not None:
        return enum_value(field.enum_type, value, where)
    if isinstance(value, np.generic):
        return value.item()
    return value


def matrix(values, width, where):
    """values as a float64 array of rows x width (width None: any)."""
    array = np.asarray(values, dtype=np.float64)
    if array.ndim != 2 or (width is not None and array.shape[1] != width):
        wanted = "rows x " + (str(width) if width is not None else "columns")
        raise ValueError(f"{where}: expected a {wanted} array, got shape "
                         f"{array.shape}")
    return array


def from_rows(rows, width):
    """Row messages of `width` values each as a float64 array."""
    flat = np.fromiter((v for row in rows for v in row.values),
                       dtype=np.float64, count=len(rows) * width)
    return flat.reshape(len(rows), width)


def poses(array):
    """Pose messages of the rows (x, y, theta) of a rows x 3 array."""
    return [types_pb2.Pose(x=x, y=y, theta=theta)
            for x, y, theta in array.tolist()]

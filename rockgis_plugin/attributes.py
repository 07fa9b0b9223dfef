"""The one reader of numbers in attribute values (release points, IBSD, analysed layers).

An attribute may hold a number, a text holding a number, NULL or an empty text; every
error names the layer (parameter), the field and the feature, in words a geologist reads.
"""
import numpy as np
from qgis.core import QgsProcessingException

from .compat import is_text_field


def match_fields(fields, names, layer_name):
    """lower-case name -> actual name of the fields of ``fields`` (QgsFields) whose names are
    in ``names`` (lower case), matched without regard to case; two fields that differ only in
    case are an error naming the layer."""
    present = {}
    for field in fields:
        low = field.name().lower()
        if low in names:
            if low in present:
                raise QgsProcessingException(
                    "{} has two fields named '{}' and '{}' (fields are matched without "
                    "regard to case); rename one.".format(layer_name, present[low],
                                                          field.name()))
            present[low] = field.name()
    return present


def check_numeric_field(fields, name, layer_name, meaning):
    """QgsProcessingException unless field ``name`` holds numbers, or text (its values are
    then checked one by one by attribute_number); ``meaning`` says what it should hold."""
    field = fields.field(fields.lookupField(name))
    if field.isNumeric() or is_text_field(field):
        return
    raise QgsProcessingException(
        "{}: field '{}' is of type {}; it must be numeric ({}).".format(
            layer_name, name, field.typeName(), meaning))


def is_null(raw):
    """True for NULL (None, a null QVariant) and for an empty or blank text."""
    if raw is None or (hasattr(raw, "isNull") and raw.isNull()):
        return True
    return isinstance(raw, str) and not raw.strip()


def attribute_number(raw, layer_name, field, fid, kind="float", allow_null=False):
    """The float of an attribute value ``raw`` of feature ``fid``.

    ``kind`` "int": the value must be a whole number. NULL (is_null) gives None when
    ``allow_null`` (the caller then takes its default), else it is refused as not a number.
    Raises QgsProcessingException for a value that is not a finite number.
    """
    if is_null(raw):
        if allow_null:
            return None
        if not isinstance(raw, str):
            raw = None  # a null QVariant, said as None
    try:
        number = float(raw)
    except (TypeError, ValueError):
        raise QgsProcessingException(
            "{}: field '{}' of feature {} is not a number ({!r}); fill in or remove that "
            "feature.".format(layer_name, field, fid, raw)) from None
    if not np.isfinite(number):
        raise QgsProcessingException(
            "{}: field '{}' of feature {} is not a finite number ({}).".format(
                layer_name, field, fid, number))
    if kind == "int" and number != round(number):
        raise QgsProcessingException("{}: field '{}' of feature {} must be a whole number "
                                     "(got {:g}).".format(layer_name, field, fid, number))
    return number

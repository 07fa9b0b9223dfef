"""The one reader of numbers in attribute values (release points, IBSD, analysed layers).

An attribute may hold a number, a text holding a number, NULL or an empty text; every
error names the layer (parameter), the field and the feature, in words a geologist reads.
"""
import numpy as np
from qgis.core import QgsProcessingException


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

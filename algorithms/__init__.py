"""The RockGIS Processing algorithms, one per module.

To add an algorithm: one import line and one entry in ``ALGORITHMS`` (the classes; the
provider instantiates each).
"""

ALGORITHMS = [
]

"""The RockGIS Processing provider."""

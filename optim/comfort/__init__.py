"""Comfort: ISO 2631-1 weighted metrics, exposure, ISO 8608 roads and ride comfort.

Modules
-------
- ``metrics``: frequency weightings and the ISO 2631-1 signal metrics (r.m.s., MTVV, VDV)
- ``exposure``: multi-axis totals, A(8) and the health guidance zones
- ``road``: ISO 8608 road classes and seeded road profiles
- ``ride``: ride comfort of a design on a road, in frequency and time
"""

"""Bundled data files (see SOURCES.md): default camera, Hiro and Kanji patterns, a Hiro image."""

from pathlib import Path

__all__ = ["DATA_DIR", "data_path"]

DATA_DIR = Path(__file__).resolve().parent


def data_path(name: str) -> Path:
    """Path of a bundled data file, e.g. ``data_path("patt.hiro")``."""
    return DATA_DIR / name

"""Ground motions: the :class:`GroundMotion` record, its readers and its processing."""

from .formats import detect_format, read_record

__all__ = ["detect_format", "read_record"]

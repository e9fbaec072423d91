"""Syntax shared by every specification language: the formula AST (`formula`)."""

from __future__ import annotations

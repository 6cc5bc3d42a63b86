"""Reporting: figures (matplotlib), run folders, the HTML reproduction report (Jinja2) and
animations (MuJoCo offscreen rendering, with a matplotlib fallback).

May import: everything below it, matplotlib, Jinja2, imageio, MuJoCo (for rendering only).
"""

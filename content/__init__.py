"""Ballworld's content, made by the project itself (``build_content.py``): MD2 models and PCX skins.

It is a package only so that a plain ``pip install .`` ships ``models/``
beside ``games/``, where the world configurations look for it.
"""

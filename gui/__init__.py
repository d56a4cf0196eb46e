"""The growmorph editor (PySide6). ``gui.model`` is plain Python; the widgets observe it."""

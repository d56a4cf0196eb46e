import os

os.environ.setdefault("QT_QPA_PLATFORM", "offscreen")
os.environ.setdefault("GROWMORPH_EDITOR_NO_PROMPT", "1")

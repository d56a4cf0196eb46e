"""Write the built-in example shapes as SVG files next to this script.

Coordinates are kept as they are, so each pair keeps its mutual position:
``growmorph morph examples/tentacles-source.svg examples/tentacles-target.svg -o out.svg``.
"""

from pathlib import Path

from growmorph.examples import EXAMPLES, example_pair
from growmorph.io.svg_out import static_svg, write_text

HERE = Path(__file__).resolve().parent

if __name__ == "__main__":
    for name in EXAMPLES:
        for role, ring in zip(("source", "target"), example_pair(name)):
            print(write_text(static_svg([ring], fit=False), HERE / f"{name}-{role}.svg"))

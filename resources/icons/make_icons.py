"""Writes the command icons (64x64 SVG) of the Faceton Workbench. Run with any Python:
``python3 resources/icons/make_icons.py``. The workbench icon FacetonWorkbench.svg is
drawn by hand and not touched here."""

import os

HERE = os.path.dirname(os.path.abspath(__file__))
INK = "#1d2b3f"
YELLOW, GRAY, RED, BLUE, GREEN = "#f2d233", "#a3a6ab", "#d8322a", "#5d7ba6", "#3f9a4a"


def disk(cx, cy, rx=14, ry=7, fill=GRAY, normal=True):
    s = f'<ellipse cx="{cx}" cy="{cy}" rx="{rx}" ry="{ry}" fill="{fill}" stroke="{INK}" stroke-width="2"/>'
    if normal:
        s += f'<line x1="{cx}" y1="{cy}" x2="{cx}" y2="{cy - 2 * ry - 4}" stroke="{INK}" stroke-width="2.5"/>'
        s += f'<polygon points="{cx - 4},{cy - 2 * ry - 2} {cx + 4},{cy - 2 * ry - 2} {cx},{cy - 2 * ry - 9}" fill="{INK}"/>'
    return s


def box(fill="#c9d6e8"):
    return (f'<polygon points="8,44 32,56 32,28 8,16" fill="#8aa4c8" stroke="{INK}" stroke-width="2"/>'
            f'<polygon points="32,56 56,44 56,16 32,28" fill="{BLUE}" stroke="{INK}" stroke-width="2"/>'
            f'<polygon points="8,16 32,4 56,16 32,28" fill="{fill}" stroke="{INK}" stroke-width="2"/>')


def plus(x=50, y=50, c=GREEN):
    return (f'<circle cx="{x}" cy="{y}" r="11" fill="{c}" stroke="{INK}" stroke-width="1.5"/>'
            f'<path d="M{x - 6},{y} h12 M{x},{y - 6} v12" stroke="#fff" stroke-width="3.5"/>')


def wall(points, fill=GRAY):
    return f'<polygon points="{points}" fill="{fill}" stroke="{INK}" stroke-width="2"/>'


ICONS = {
    "Faceton_Faceton": disk(32, 40, 22, 11),
    "Faceton_ActiveFaceton": disk(32, 40, 22, 11, YELLOW),
    "Faceton_NewModel": box() + plus(),
    "Faceton_AddFaceton": disk(28, 38, 20, 10, YELLOW) + plus(),
    "Faceton_Place": disk(32, 46, 22, 11, GRAY, False) + disk(32, 26, 16, 8, YELLOW)
    + f'<path d="M32,36 v8" stroke="{INK}" stroke-width="3" stroke-dasharray="2,2"/>',
    "Faceton_PushPull": wall("10,22 38,14 38,50 10,58", "#c2c4c8")
    + f'<path d="M46,40 v-26 M40,20 l6,-8 6,8 M46,44 v12 M40,50 l6,8 6,-8" stroke="{INK}" '
    f'stroke-width="3" fill="none"/>' + disk(24, 36, 9, 12, YELLOW, False),
    "Faceton_AddDual": wall("8,20 30,30 30,58 8,48") + wall("30,30 56,20 56,48 30,58", "#c2c4c8") + plus(50, 12),
    "Faceton_AddTripleBeam": wall("6,14 22,22 22,54 6,46") + wall("42,22 58,14 58,46 42,54", "#c2c4c8")
    + wall("6,14 22,22 42,22 58,14 42,8 22,8", "#d9dadc") + plus(32, 48),
    "Faceton_AddTripleCorner": wall("32,30 8,20 8,48 32,58") + wall("32,30 56,20 56,48 32,58", "#c2c4c8")
    + wall("32,30 8,20 32,10 56,20", "#d9dadc") + plus(50, 12),
    "Faceton_AddQuadPillar": wall("20,10 32,16 32,58 20,52") + wall("32,16 44,10 44,52 32,58", "#c2c4c8")
    + wall("20,10 32,4 44,10 32,16", "#d9dadc") + plus(52, 48),
    "Faceton_AddCylinder": f'<path d="M14,14 v36 a18,8 0 0 0 36,0 v-36" fill="#c2c4c8" stroke="{INK}" stroke-width="2"/>'
    f'<ellipse cx="32" cy="14" rx="18" ry="8" fill="#d9dadc" stroke="{INK}" stroke-width="2"/>'
    f'<path d="M23,20 v36 M41,20 v36" stroke="{INK}" stroke-width="1"/>' + plus(52, 50),
    "Faceton_EditPreset": wall("20,10 32,16 32,58 20,52") + wall("32,16 44,10 44,52 32,58", "#c2c4c8")
    + f'<path d="M40,56 l18,-18 4,4 -18,18 -6,2 z" fill="{YELLOW}" stroke="{INK}" stroke-width="2"/>',
    "Faceton_Group": disk(18, 44, 12, 6, RED, False) + disk(46, 44, 12, 6, RED, False)
    + disk(32, 26, 12, 6, GRAY, False)
    + f'<ellipse cx="32" cy="26" rx="15" ry="8" fill="none" stroke="#5a0000" stroke-width="2.5"/>'
    + f'<rect x="3" y="14" width="58" height="44" rx="8" fill="none" stroke="{INK}" stroke-width="2" stroke-dasharray="5,3"/>',
    "Faceton_SetKernel": disk(18, 46, 12, 6, RED, False) + disk(46, 46, 12, 6, RED, False)
    + disk(32, 24, 14, 7, GRAY, True)
    + f'<ellipse cx="32" cy="24" rx="18" ry="10" fill="none" stroke="#5a0000" stroke-width="3"/>',
    "Faceton_Ungroup": disk(14, 44, 11, 5, GRAY, False) + disk(50, 44, 11, 5, GRAY, False)
    + disk(32, 22, 11, 5, GRAY, False)
    + f'<path d="M22,34 l-6,6 M42,34 l6,6 M32,30 v-4" stroke="{RED}" stroke-width="3"/>'
    + f'<rect x="3" y="10" width="58" height="48" rx="8" fill="none" stroke="{RED}" stroke-width="2" stroke-dasharray="3,6"/>',
    "Faceton_ToSolids": box("#e0c36a"),
    "Faceton_ExportIFC": box() + f'<rect x="30" y="36" width="32" height="20" rx="3" fill="{GREEN}" stroke="{INK}" stroke-width="1.5"/>'
    f'<text x="46" y="51" font-family="sans-serif" font-size="12" font-weight="bold" fill="#fff" text-anchor="middle">IFC</text>',
    "Faceton_ConnectDevice": f'<rect x="20" y="26" width="24" height="32" rx="6" fill="{BLUE}" stroke="{INK}" stroke-width="2"/>'
    + disk(32, 16, 14, 6, YELLOW, False) + f'<circle cx="50" cy="50" r="9" fill="{GREEN}" stroke="{INK}" stroke-width="1.5"/>',
    "Faceton_DisconnectDevice": f'<rect x="20" y="26" width="24" height="32" rx="6" fill="{BLUE}" stroke="{INK}" stroke-width="2"/>'
    + disk(32, 16, 14, 6, GRAY, False) + f'<circle cx="50" cy="50" r="9" fill="{RED}" stroke="{INK}" stroke-width="1.5"/>'
    + '<path d="M45,45 l10,10 M55,45 l-10,10" stroke="#fff" stroke-width="3"/>',
    "Faceton_RecordSession": f'<rect x="8" y="14" width="48" height="36" rx="6" fill="#e8ebf0" stroke="{INK}" stroke-width="2"/>'
    f'<circle cx="32" cy="32" r="11" fill="{RED}" stroke="{INK}" stroke-width="1.5"/>',
    "Faceton_ReplaySession": f'<rect x="8" y="14" width="48" height="36" rx="6" fill="#e8ebf0" stroke="{INK}" stroke-width="2"/>'
    f'<polygon points="25,21 25,43 44,32" fill="{GREEN}" stroke="{INK}" stroke-width="1.5"/>',
    "Faceton_ToggleSnap": ''.join(f'<circle cx="{x}" cy="{y}" r="2" fill="{INK}"/>' for x in (12, 24, 36, 48) for y in (12, 24, 36, 48))
    + f'<path d="M14,52 a22,22 0 0 1 22,-22" fill="none" stroke="{INK}" stroke-width="2"/>'
    + f'<path d="M10,54 L50,14" stroke="{RED}" stroke-width="4"/><circle cx="36" cy="28" r="5" fill="{YELLOW}" stroke="{INK}" stroke-width="1.5"/>',
}


def main():
    for name, body in ICONS.items():
        with open(os.path.join(HERE, name + ".svg"), "w") as f:
            f.write('<svg xmlns="http://www.w3.org/2000/svg" width="64" height="64" '
                    f'viewBox="0 0 64 64">{body}</svg>\n')


if __name__ == "__main__":
    main()

<?xml version="1.0" encoding="utf-8"?>
<!DOCTYPE TS>
<TS version="2.1">
<context>
    <name>Faceton_AddCylinder</name>
    <message>
        <location filename="../../FacetonWorkbench/gui/presets.py" line="33"/>
        <source>Cylinder group</source>
        <translation type="unfinished"></translation>
    </message>
    <message>
        <location filename="../../FacetonWorkbench/gui/presets.py" line="34"/>
        <source>Facetons round a circle: a rounded pillar or a curved roof</source>
        <translation type="unfinished"></translation>
    </message>
</context>
<context>
    <name>Faceton_AddDual</name>
    <message>
        <location filename="../../FacetonWorkbench/gui/presets.py" line="23"/>
        <source>Dual group</source>
        <translation type="unfinished"></translation>
    </message>
    <message>
        <location filename="../../FacetonWorkbench/gui/presets.py" line="24"/>
        <source>Two perpendicular facetons: a two-sided beam</source>
        <translation type="unfinished"></translation>
    </message>
</context>
<context>
    <name>Faceton_AddFaceton</name>
    <message>
        <location filename="../../FacetonWorkbench/gui/commands.py" line="138"/>
        <source>Add faceton</source>
        <translation type="unfinished"></translation>
    </message>
    <message>
        <location filename="../../FacetonWorkbench/gui/commands.py" line="139"/>
        <source>Adds a faceton in front of the view, facing you (or at the device pose when a device is connected)</source>
        <translation type="unfinished"></translation>
    </message>
</context>
<context>
    <name>Faceton_AddQuadPillar</name>
    <message>
        <location filename="../../FacetonWorkbench/gui/presets.py" line="31"/>
        <source>Quad pillar</source>
        <translation type="unfinished"></translation>
    </message>
    <message>
        <location filename="../../FacetonWorkbench/gui/presets.py" line="32"/>
        <source>Four facetons round a square: a pillar</source>
        <translation type="unfinished"></translation>
    </message>
</context>
<context>
    <name>Faceton_AddTripleBeam</name>
    <message>
        <location filename="../../FacetonWorkbench/gui/presets.py" line="25"/>
        <source>Triple beam</source>
        <translation type="unfinished"></translation>
    </message>
    <message>
        <location filename="../../FacetonWorkbench/gui/presets.py" line="26"/>
        <source>Three facetons: a three-sided beam</source>
        <translation type="unfinished"></translation>
    </message>
</context>
<context>
    <name>Faceton_AddTripleCorner</name>
    <message>
        <location filename="../../FacetonWorkbench/gui/presets.py" line="27"/>
        <source>Triple corner</source>
        <translation type="unfinished"></translation>
    </message>
    <message>
        <location filename="../../FacetonWorkbench/gui/presets.py" line="29"/>
        <source>Three mutually perpendicular facetons: a corner</source>
        <translation type="unfinished"></translation>
    </message>
</context>
<context>
    <name>Faceton_ConnectDevice</name>
    <message>
        <location filename="../../FacetonWorkbench/gui/commands.py" line="420"/>
        <source>Connect device</source>
        <translation type="unfinished"></translation>
    </message>
    <message>
        <location filename="../../FacetonWorkbench/gui/commands.py" line="421"/>
        <source>Connects the 6-DoF device of the preferences: the active faceton follows it</source>
        <translation type="unfinished"></translation>
    </message>
</context>
<context>
    <name>Faceton_DisconnectDevice</name>
    <message>
        <location filename="../../FacetonWorkbench/gui/commands.py" line="435"/>
        <source>Disconnect device</source>
        <translation type="unfinished"></translation>
    </message>
    <message>
        <location filename="../../FacetonWorkbench/gui/commands.py" line="436"/>
        <source>Stops the device; the current gesture is committed</source>
        <translation type="unfinished"></translation>
    </message>
</context>
<context>
    <name>Faceton_EditPreset</name>
    <message>
        <location filename="../../FacetonWorkbench/gui/commands.py" line="234"/>
        <source>Edit group parameters</source>
        <translation type="unfinished"></translation>
    </message>
    <message>
        <location filename="../../FacetonWorkbench/gui/commands.py" line="235"/>
        <source>Edits scale, radius and segments of the selected predefined group, with live preview</source>
        <translation type="unfinished"></translation>
    </message>
</context>
<context>
    <name>Faceton_ExportIFC</name>
    <message>
        <location filename="../../FacetonWorkbench/gui/commands.py" line="384"/>
        <source>Export IFC...</source>
        <translation type="unfinished"></translation>
    </message>
    <message>
        <location filename="../../FacetonWorkbench/gui/commands.py" line="385"/>
        <source>Converts the model to BIM objects (site, building, storey, components) and writes an IFC file</source>
        <translation type="unfinished"></translation>
    </message>
</context>
<context>
    <name>Faceton_Group</name>
    <message>
        <location filename="../../FacetonWorkbench/gui/commands.py" line="252"/>
        <source>Group selection</source>
        <translation type="unfinished"></translation>
    </message>
    <message>
        <location filename="../../FacetonWorkbench/gui/commands.py" line="253"/>
        <source>Groups the selected facetons and groups; the first selected faceton is the kernel, the group's handle</source>
        <translation type="unfinished"></translation>
    </message>
</context>
<context>
    <name>Faceton_NewModel</name>
    <message>
        <location filename="../../FacetonWorkbench/gui/commands.py" line="119"/>
        <source>New faceton model</source>
        <translation type="unfinished"></translation>
    </message>
    <message>
        <location filename="../../FacetonWorkbench/gui/commands.py" line="120"/>
        <source>Creates a building: the root of a faceton tree, whose shape is the bounded shell of its facetons</source>
        <translation type="unfinished"></translation>
    </message>
</context>
<context>
    <name>Faceton_Place</name>
    <message>
        <location filename="../../FacetonWorkbench/gui/commands.py" line="167"/>
        <source>Place active faceton</source>
        <translation type="unfinished"></translation>
    </message>
    <message>
        <location filename="../../FacetonWorkbench/gui/commands.py" line="168"/>
        <source>Places the faceton the device is carrying (the yellow disk); a new one is attached to the device</source>
        <translation type="unfinished"></translation>
    </message>
</context>
<context>
    <name>Faceton_Preferences</name>
    <message>
        <location filename="../../FacetonWorkbench/gui/commands.py" line="518"/>
        <source>Preferences...</source>
        <translation type="unfinished"></translation>
    </message>
    <message>
        <location filename="../../FacetonWorkbench/gui/commands.py" line="519"/>
        <source>Device, snapping and scene settings</source>
        <translation type="unfinished"></translation>
    </message>
</context>
<context>
    <name>Faceton_RecordSession</name>
    <message>
        <location filename="../../FacetonWorkbench/gui/commands.py" line="450"/>
        <source>Record device session...</source>
        <translation type="unfinished"></translation>
    </message>
    <message>
        <location filename="../../FacetonWorkbench/gui/commands.py" line="451"/>
        <source>Records the connected device to a session file; run again to stop</source>
        <translation type="unfinished"></translation>
    </message>
</context>
<context>
    <name>Faceton_ReplaySession</name>
    <message>
        <location filename="../../FacetonWorkbench/gui/commands.py" line="472"/>
        <source>Replay device session...</source>
        <translation type="unfinished"></translation>
    </message>
    <message>
        <location filename="../../FacetonWorkbench/gui/commands.py" line="473"/>
        <source>Drives the model with a recorded session, as if the device were there</source>
        <translation type="unfinished"></translation>
    </message>
</context>
<context>
    <name>Faceton_SetKernel</name>
    <message>
        <location filename="../../FacetonWorkbench/gui/commands.py" line="284"/>
        <source>Set kernel</source>
        <translation type="unfinished"></translation>
    </message>
    <message>
        <location filename="../../FacetonWorkbench/gui/commands.py" line="285"/>
        <source>Makes the selected faceton the kernel (the handle) of its group</source>
        <translation type="unfinished"></translation>
    </message>
</context>
<context>
    <name>Faceton_ToSolids</name>
    <message>
        <location filename="../../FacetonWorkbench/gui/commands.py" line="360"/>
        <source>Convert to solids</source>
        <translation type="unfinished"></translation>
    </message>
    <message>
        <location filename="../../FacetonWorkbench/gui/commands.py" line="361"/>
        <source>Makes one solid per closed shell of the model; an open model names the facetons with open edges</source>
        <translation type="unfinished"></translation>
    </message>
</context>
<context>
    <name>Faceton_ToggleSnap</name>
    <message>
        <location filename="../../FacetonWorkbench/gui/commands.py" line="492"/>
        <source>Snapping</source>
        <translation type="unfinished"></translation>
    </message>
    <message>
        <location filename="../../FacetonWorkbench/gui/commands.py" line="493"/>
        <source>Snaps driven facetons: angle steps, grid, and coplanar with a nearby faceton (see the preferences)</source>
        <translation type="unfinished"></translation>
    </message>
</context>
<context>
    <name>Faceton_Ungroup</name>
    <message>
        <location filename="../../FacetonWorkbench/gui/commands.py" line="308"/>
        <source>Ungroup</source>
        <translation type="unfinished"></translation>
    </message>
    <message>
        <location filename="../../FacetonWorkbench/gui/commands.py" line="309"/>
        <source>Dissolves the selected group: its members move to the group's parent, where they are now</source>
        <translation type="unfinished"></translation>
    </message>
</context>
<context>
    <name>Facetons</name>
    <message>
        <location filename="../../FacetonWorkbench/gui/commands.py" line="74"/>
        <source>Facetons</source>
        <translation type="unfinished"></translation>
    </message>
    <message>
        <location filename="../../FacetonWorkbench/gui/commands.py" line="149"/>
        <source>make a faceton model first</source>
        <translation type="unfinished"></translation>
    </message>
    <message>
        <location filename="../../FacetonWorkbench/gui/commands.py" line="150"/>
        <source>Add faceton</source>
        <translation type="unfinished"></translation>
    </message>
    <message>
        <location filename="../../FacetonWorkbench/gui/commands.py" line="183"/>
        <source>Place</source>
        <translation type="unfinished"></translation>
    </message>
    <message>
        <location filename="../../FacetonWorkbench/gui/commands.py" line="270"/>
        <source>Group</source>
        <translation type="unfinished"></translation>
    </message>
    <message>
        <location filename="../../FacetonWorkbench/gui/commands.py" line="329"/>
        <source>Ungroup</source>
        <translation type="unfinished"></translation>
    </message>
    <message>
        <location filename="../../FacetonWorkbench/gui/commands.py" line="375"/>
        <source>Convert to solids</source>
        <translation type="unfinished"></translation>
    </message>
    <message>
        <location filename="../../FacetonWorkbench/gui/commands.py" line="378"/>
        <source>Facetons: {n} solid(s), {v:.3f} m³</source>
        <translation type="unfinished"></translation>
    </message>
    <message>
        <location filename="../../FacetonWorkbench/gui/commands.py" line="394"/>
        <source>Export IFC</source>
        <translation type="unfinished"></translation>
    </message>
    <message>
        <location filename="../../FacetonWorkbench/gui/commands.py" line="412"/>
        <source>Facetons: wrote {path}</source>
        <translation type="unfinished"></translation>
    </message>
    <message>
        <location filename="../../FacetonWorkbench/gui/commands.py" line="464"/>
        <source>Record session</source>
        <translation type="unfinished"></translation>
    </message>
    <message>
        <location filename="../../FacetonWorkbench/gui/commands.py" line="482"/>
        <source>Replay session</source>
        <translation type="unfinished"></translation>
    </message>
    <message>
        <location filename="../../FacetonWorkbench/gui/commands.py" line="511"/>
        <source>Facetons: snapping {state}</source>
        <translation type="unfinished"></translation>
    </message>
    <message>
        <location filename="../../FacetonWorkbench/gui/commands.py" line="512"/>
        <source>on</source>
        <translation type="unfinished"></translation>
    </message>
    <message>
        <location filename="../../FacetonWorkbench/gui/commands.py" line="512"/>
        <source>off</source>
        <translation type="unfinished"></translation>
    </message>
    <message>
        <location filename="../../FacetonWorkbench/gui/device.py" line="124"/>
        <source>Device: not connected</source>
        <translation type="unfinished"></translation>
    </message>
    <message>
        <location filename="../../FacetonWorkbench/gui/device.py" line="141"/>
        <source>Facetons: no faceton model to drive. Make one with 'New faceton model' (or select one) and connect again.</source>
        <translation type="unfinished"></translation>
    </message>
    <message>
        <location filename="../../FacetonWorkbench/gui/device.py" line="148"/>
        <source>Facetons: cannot open device {url}: {err}</source>
        <translation type="unfinished"></translation>
    </message>
    <message>
        <location filename="../../FacetonWorkbench/gui/device.py" line="150"/>
        <source>Device: error</source>
        <translation type="unfinished"></translation>
    </message>
    <message>
        <location filename="../../FacetonWorkbench/gui/device.py" line="165"/>
        <source>Facetons: device {url} connected to {model}</source>
        <translation type="unfinished"></translation>
    </message>
    <message>
        <location filename="../../FacetonWorkbench/gui/device.py" line="188"/>
        <source>Facetons: the device thread did not stop in time</source>
        <translation type="unfinished"></translation>
    </message>
    <message>
        <location filename="../../FacetonWorkbench/gui/device.py" line="201"/>
        <source>Facetons: connect a device before recording</source>
        <translation type="unfinished"></translation>
    </message>
    <message>
        <location filename="../../FacetonWorkbench/gui/device.py" line="207"/>
        <source>Facetons: cannot record to {path}: {err}</source>
        <translation type="unfinished"></translation>
    </message>
    <message>
        <location filename="../../FacetonWorkbench/gui/device.py" line="210"/>
        <source>Facetons: recording the device to {path}</source>
        <translation type="unfinished"></translation>
    </message>
    <message>
        <location filename="../../FacetonWorkbench/gui/device.py" line="218"/>
        <source>Facetons: recorded {n} records to {path}</source>
        <translation type="unfinished"></translation>
    </message>
    <message>
        <location filename="../../FacetonWorkbench/gui/device.py" line="256"/>
        <source>Facetons: the replayed session ended</source>
        <translation type="unfinished"></translation>
    </message>
    <message>
        <location filename="../../FacetonWorkbench/gui/device.py" line="333"/>
        <source>following</source>
        <translation type="unfinished"></translation>
    </message>
    <message>
        <location filename="../../FacetonWorkbench/gui/device.py" line="334"/>
        <source>grabbing</source>
        <translation type="unfinished"></translation>
    </message>
    <message>
        <location filename="../../FacetonWorkbench/gui/device.py" line="335"/>
        <source>paused</source>
        <translation type="unfinished"></translation>
    </message>
    <message>
        <location filename="../../FacetonWorkbench/gui/device.py" line="336"/>
        <source>idle</source>
        <translation type="unfinished"></translation>
    </message>
    <message>
        <location filename="../../FacetonWorkbench/gui/device.py" line="339"/>
        <source>Device: {state}, {hz:.0f} Hz, {what}</source>
        <translation type="unfinished"></translation>
    </message>
    <message>
        <location filename="../../FacetonWorkbench/gui/device.py" line="342"/>
        <source>Device: {state}</source>
        <translation type="unfinished"></translation>
    </message>
    <message>
        <location filename="../../FacetonWorkbench/gui/device.py" line="346"/>
        <source>[REC]</source>
        <translation type="unfinished"></translation>
    </message>
    <message>
        <location filename="../../FacetonWorkbench/gui/taskpanels.py" line="32"/>
        <source>Predefined group: {kind}</source>
        <translation type="unfinished"></translation>
    </message>
    <message>
        <location filename="../../FacetonWorkbench/gui/taskpanels.py" line="51"/>
        <source>Size X</source>
        <translation type="unfinished"></translation>
    </message>
    <message>
        <location filename="../../FacetonWorkbench/gui/taskpanels.py" line="52"/>
        <source>Size Y</source>
        <translation type="unfinished"></translation>
    </message>
    <message>
        <location filename="../../FacetonWorkbench/gui/taskpanels.py" line="53"/>
        <source>Size Z</source>
        <translation type="unfinished"></translation>
    </message>
    <message>
        <location filename="../../FacetonWorkbench/gui/taskpanels.py" line="54"/>
        <source>Radius</source>
        <translation type="unfinished"></translation>
    </message>
    <message>
        <location filename="../../FacetonWorkbench/gui/taskpanels.py" line="63"/>
        <source>Segments</source>
        <translation type="unfinished"></translation>
    </message>
    <message>
        <location filename="../../FacetonWorkbench/gui/taskpanels.py" line="65"/>
        <source>Sweep</source>
        <translation type="unfinished"></translation>
    </message>
    <message>
        <location filename="../../FacetonWorkbench/gui/taskpanels.py" line="96"/>
        <source>{n} facetons</source>
        <translation type="unfinished"></translation>
    </message>
    <message>
        <location filename="../../FacetonWorkbench/gui/workbench.py" line="65"/>
        <source>Faceton device status</source>
        <translation type="unfinished"></translation>
    </message>
</context>
<context>
    <name>Workbench</name>
    <message>
        <location filename="../../FacetonWorkbench/gui/workbench.py" line="11"/>
        <source>Faceton model</source>
        <translation type="unfinished"></translation>
    </message>
    <message>
        <location filename="../../FacetonWorkbench/gui/workbench.py" line="12"/>
        <source>Faceton groups</source>
        <translation type="unfinished"></translation>
    </message>
    <message>
        <location filename="../../FacetonWorkbench/gui/workbench.py" line="14"/>
        <source>Faceton results</source>
        <translation type="unfinished"></translation>
    </message>
    <message>
        <location filename="../../FacetonWorkbench/gui/workbench.py" line="15"/>
        <source>Faceton device</source>
        <translation type="unfinished"></translation>
    </message>
    <message>
        <location filename="../../FacetonWorkbench/gui/workbench.py" line="26"/>
        <source>&amp;Facetons</source>
        <translation type="unfinished"></translation>
    </message>
    <message>
        <location filename="../../FacetonWorkbench/gui/workbench.py" line="28"/>
        <source>Predefined groups</source>
        <translation type="unfinished"></translation>
    </message>
</context>
</TS>

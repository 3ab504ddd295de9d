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
        <location filename="../../FacetonWorkbench/gui/commands.py" line="175"/>
        <source>Add faceton</source>
        <translation type="unfinished"></translation>
    </message>
    <message>
        <location filename="../../FacetonWorkbench/gui/commands.py" line="176"/>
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
        <location filename="../../FacetonWorkbench/gui/commands.py" line="476"/>
        <source>Connect device</source>
        <translation type="unfinished"></translation>
    </message>
    <message>
        <location filename="../../FacetonWorkbench/gui/commands.py" line="477"/>
        <source>Connects the 6-DoF device of the preferences: the active faceton follows it</source>
        <translation type="unfinished"></translation>
    </message>
</context>
<context>
    <name>Faceton_DisconnectDevice</name>
    <message>
        <location filename="../../FacetonWorkbench/gui/commands.py" line="491"/>
        <source>Disconnect device</source>
        <translation type="unfinished"></translation>
    </message>
    <message>
        <location filename="../../FacetonWorkbench/gui/commands.py" line="492"/>
        <source>Stops the device; the current gesture is committed</source>
        <translation type="unfinished"></translation>
    </message>
</context>
<context>
    <name>Faceton_EditPreset</name>
    <message>
        <location filename="../../FacetonWorkbench/gui/commands.py" line="289"/>
        <source>Edit group parameters</source>
        <translation type="unfinished"></translation>
    </message>
    <message>
        <location filename="../../FacetonWorkbench/gui/commands.py" line="290"/>
        <source>Edits scale, radius and segments of the selected predefined group, with live preview</source>
        <translation type="unfinished"></translation>
    </message>
</context>
<context>
    <name>Faceton_ExportIFC</name>
    <message>
        <location filename="../../FacetonWorkbench/gui/commands.py" line="440"/>
        <source>Export IFC...</source>
        <translation type="unfinished"></translation>
    </message>
    <message>
        <location filename="../../FacetonWorkbench/gui/commands.py" line="441"/>
        <source>Converts the model to BIM objects (site, building, storey, components) and writes an IFC file</source>
        <translation type="unfinished"></translation>
    </message>
</context>
<context>
    <name>Faceton_Group</name>
    <message>
        <location filename="../../FacetonWorkbench/gui/commands.py" line="307"/>
        <source>Group selection</source>
        <translation type="unfinished"></translation>
    </message>
    <message>
        <location filename="../../FacetonWorkbench/gui/commands.py" line="308"/>
        <source>Groups the selected facetons and groups; the first selected faceton is the kernel, the group's handle</source>
        <translation type="unfinished"></translation>
    </message>
</context>
<context>
    <name>Faceton_NewModel</name>
    <message>
        <location filename="../../FacetonWorkbench/gui/commands.py" line="153"/>
        <source>New faceton model</source>
        <translation type="unfinished"></translation>
    </message>
    <message>
        <location filename="../../FacetonWorkbench/gui/commands.py" line="154"/>
        <source>Creates a building: the root of a faceton tree, whose shape is the bounded shell of its facetons</source>
        <translation type="unfinished"></translation>
    </message>
</context>
<context>
    <name>Faceton_Place</name>
    <message>
        <location filename="../../FacetonWorkbench/gui/commands.py" line="207"/>
        <source>Place active faceton</source>
        <translation type="unfinished"></translation>
    </message>
    <message>
        <location filename="../../FacetonWorkbench/gui/commands.py" line="208"/>
        <source>Places the faceton the device is carrying (the yellow disk); a new one is attached to the device</source>
        <translation type="unfinished"></translation>
    </message>
</context>
<context>
    <name>Faceton_Preferences</name>
    <message>
        <location filename="../../FacetonWorkbench/gui/commands.py" line="574"/>
        <source>Preferences...</source>
        <translation type="unfinished"></translation>
    </message>
    <message>
        <location filename="../../FacetonWorkbench/gui/commands.py" line="575"/>
        <source>Device, snapping and scene settings</source>
        <translation type="unfinished"></translation>
    </message>
</context>
<context>
    <name>Faceton_PushPull</name>
    <message>
        <location filename="../../FacetonWorkbench/gui/commands.py" line="229"/>
        <source>Push / pull</source>
        <translation type="unfinished"></translation>
    </message>
    <message>
        <location filename="../../FacetonWorkbench/gui/commands.py" line="230"/>
        <source>Drag a faceton along its normal with the mouse (left button); the shells follow, Esc ends the tool</source>
        <translation type="unfinished"></translation>
    </message>
</context>
<context>
    <name>Faceton_RecordSession</name>
    <message>
        <location filename="../../FacetonWorkbench/gui/commands.py" line="506"/>
        <source>Record device session...</source>
        <translation type="unfinished"></translation>
    </message>
    <message>
        <location filename="../../FacetonWorkbench/gui/commands.py" line="507"/>
        <source>Records the connected device to a session file; run again to stop</source>
        <translation type="unfinished"></translation>
    </message>
</context>
<context>
    <name>Faceton_ReplaySession</name>
    <message>
        <location filename="../../FacetonWorkbench/gui/commands.py" line="528"/>
        <source>Replay device session...</source>
        <translation type="unfinished"></translation>
    </message>
    <message>
        <location filename="../../FacetonWorkbench/gui/commands.py" line="529"/>
        <source>Drives the model with a recorded session, as if the device were there</source>
        <translation type="unfinished"></translation>
    </message>
</context>
<context>
    <name>Faceton_SetKernel</name>
    <message>
        <location filename="../../FacetonWorkbench/gui/commands.py" line="340"/>
        <source>Set kernel</source>
        <translation type="unfinished"></translation>
    </message>
    <message>
        <location filename="../../FacetonWorkbench/gui/commands.py" line="341"/>
        <source>Makes the selected faceton the kernel (the handle) of its group</source>
        <translation type="unfinished"></translation>
    </message>
</context>
<context>
    <name>Faceton_ToSolids</name>
    <message>
        <location filename="../../FacetonWorkbench/gui/commands.py" line="416"/>
        <source>Convert to solids</source>
        <translation type="unfinished"></translation>
    </message>
    <message>
        <location filename="../../FacetonWorkbench/gui/commands.py" line="417"/>
        <source>Makes one solid per closed shell of the model; an open model names the facetons with open edges</source>
        <translation type="unfinished"></translation>
    </message>
</context>
<context>
    <name>Faceton_ToggleSnap</name>
    <message>
        <location filename="../../FacetonWorkbench/gui/commands.py" line="548"/>
        <source>Snapping</source>
        <translation type="unfinished"></translation>
    </message>
    <message>
        <location filename="../../FacetonWorkbench/gui/commands.py" line="549"/>
        <source>Snaps driven facetons: angle steps, grid, and coplanar with a nearby faceton (see the preferences)</source>
        <translation type="unfinished"></translation>
    </message>
</context>
<context>
    <name>Faceton_Ungroup</name>
    <message>
        <location filename="../../FacetonWorkbench/gui/commands.py" line="364"/>
        <source>Ungroup</source>
        <translation type="unfinished"></translation>
    </message>
    <message>
        <location filename="../../FacetonWorkbench/gui/commands.py" line="365"/>
        <source>Dissolves the selected group: its members move to the group's parent, where they are now</source>
        <translation type="unfinished"></translation>
    </message>
</context>
<context>
    <name>Facetons</name>
    <message>
        <location filename="../../FacetonWorkbench/gui/commands.py" line="72"/>
        <source>Facetons</source>
        <translation type="unfinished"></translation>
    </message>
    <message>
        <location filename="../../FacetonWorkbench/gui/commands.py" line="106"/>
        <source>the model is not closed: {n} open edge(s) on {facetons}; move or add facetons so that these faces are bounded on every side</source>
        <translation type="unfinished"></translation>
    </message>
    <message>
        <location filename="../../FacetonWorkbench/gui/commands.py" line="185"/>
        <source>make a faceton model first</source>
        <translation type="unfinished"></translation>
    </message>
    <message>
        <location filename="../../FacetonWorkbench/gui/commands.py" line="186"/>
        <source>Add faceton</source>
        <translation type="unfinished"></translation>
    </message>
    <message>
        <location filename="../../FacetonWorkbench/gui/commands.py" line="223"/>
        <source>Place</source>
        <translation type="unfinished"></translation>
    </message>
    <message>
        <location filename="../../FacetonWorkbench/gui/commands.py" line="327"/>
        <source>Group</source>
        <translation type="unfinished"></translation>
    </message>
    <message>
        <location filename="../../FacetonWorkbench/gui/commands.py" line="385"/>
        <source>Ungroup</source>
        <translation type="unfinished"></translation>
    </message>
    <message>
        <location filename="../../FacetonWorkbench/gui/commands.py" line="431"/>
        <source>Convert to solids</source>
        <translation type="unfinished"></translation>
    </message>
    <message>
        <location filename="../../FacetonWorkbench/gui/commands.py" line="434"/>
        <source>Facetons: {n} solid(s), {v:.3f} m³</source>
        <translation type="unfinished"></translation>
    </message>
    <message>
        <location filename="../../FacetonWorkbench/gui/commands.py" line="450"/>
        <source>Export IFC</source>
        <translation type="unfinished"></translation>
    </message>
    <message>
        <location filename="../../FacetonWorkbench/gui/commands.py" line="468"/>
        <source>Facetons: wrote {path}</source>
        <translation type="unfinished"></translation>
    </message>
    <message>
        <location filename="../../FacetonWorkbench/gui/commands.py" line="520"/>
        <source>Record session</source>
        <translation type="unfinished"></translation>
    </message>
    <message>
        <location filename="../../FacetonWorkbench/gui/commands.py" line="538"/>
        <source>Replay session</source>
        <translation type="unfinished"></translation>
    </message>
    <message>
        <location filename="../../FacetonWorkbench/gui/commands.py" line="567"/>
        <source>Facetons: snapping {state}</source>
        <translation type="unfinished"></translation>
    </message>
    <message>
        <location filename="../../FacetonWorkbench/gui/commands.py" line="568"/>
        <source>on</source>
        <translation type="unfinished"></translation>
    </message>
    <message>
        <location filename="../../FacetonWorkbench/gui/commands.py" line="568"/>
        <source>off</source>
        <translation type="unfinished"></translation>
    </message>
    <message>
        <location filename="../../FacetonWorkbench/gui/device.py" line="92"/>
        <source>Facetons: restored the SpaceMouse camera settings that an earlier session had paused</source>
        <translation type="unfinished"></translation>
    </message>
    <message>
        <location filename="../../FacetonWorkbench/gui/device.py" line="150"/>
        <source>Device: not connected</source>
        <translation type="unfinished"></translation>
    </message>
    <message>
        <location filename="../../FacetonWorkbench/gui/device.py" line="169"/>
        <source>Facetons: no faceton model to drive. Make one with 'New faceton model' (or select one) and connect again.</source>
        <translation type="unfinished"></translation>
    </message>
    <message>
        <location filename="../../FacetonWorkbench/gui/device.py" line="176"/>
        <source>Facetons: cannot open device {url}: {err}</source>
        <translation type="unfinished"></translation>
    </message>
    <message>
        <location filename="../../FacetonWorkbench/gui/device.py" line="178"/>
        <source>Device: error</source>
        <translation type="unfinished"></translation>
    </message>
    <message>
        <location filename="../../FacetonWorkbench/gui/device.py" line="195"/>
        <source>Facetons: driving {model} from {url}</source>
        <translation type="unfinished"></translation>
    </message>
    <message>
        <location filename="../../FacetonWorkbench/gui/device.py" line="220"/>
        <source>Facetons: the device thread did not stop in time</source>
        <translation type="unfinished"></translation>
    </message>
    <message>
        <location filename="../../FacetonWorkbench/gui/device.py" line="233"/>
        <source>Facetons: connect a device before recording</source>
        <translation type="unfinished"></translation>
    </message>
    <message>
        <location filename="../../FacetonWorkbench/gui/device.py" line="239"/>
        <source>Facetons: cannot record to {path}: {err}</source>
        <translation type="unfinished"></translation>
    </message>
    <message>
        <location filename="../../FacetonWorkbench/gui/device.py" line="242"/>
        <source>Facetons: recording the device to {path}</source>
        <translation type="unfinished"></translation>
    </message>
    <message>
        <location filename="../../FacetonWorkbench/gui/device.py" line="250"/>
        <source>Facetons: recorded {n} records to {path}</source>
        <translation type="unfinished"></translation>
    </message>
    <message>
        <location filename="../../FacetonWorkbench/gui/device.py" line="269"/>
        <source>Facetons: the document was closed; the device is disconnected</source>
        <translation type="unfinished"></translation>
    </message>
    <message>
        <location filename="../../FacetonWorkbench/gui/device.py" line="297"/>
        <source>Facetons: the replayed session ended</source>
        <translation type="unfinished"></translation>
    </message>
    <message>
        <location filename="../../FacetonWorkbench/gui/device.py" line="374"/>
        <source>following</source>
        <translation type="unfinished"></translation>
    </message>
    <message>
        <location filename="../../FacetonWorkbench/gui/device.py" line="375"/>
        <source>grabbing</source>
        <translation type="unfinished"></translation>
    </message>
    <message>
        <location filename="../../FacetonWorkbench/gui/device.py" line="376"/>
        <source>paused</source>
        <translation type="unfinished"></translation>
    </message>
    <message>
        <location filename="../../FacetonWorkbench/gui/device.py" line="377"/>
        <source>idle</source>
        <translation type="unfinished"></translation>
    </message>
    <message>
        <location filename="../../FacetonWorkbench/gui/device.py" line="380"/>
        <source>Device: {state}, {hz:.0f} Hz, {what}</source>
        <translation type="unfinished"></translation>
    </message>
    <message>
        <location filename="../../FacetonWorkbench/gui/device.py" line="383"/>
        <source>Device: {state}</source>
        <translation type="unfinished"></translation>
    </message>
    <message>
        <location filename="../../FacetonWorkbench/gui/device.py" line="390"/>
        <source>[REC]</source>
        <translation type="unfinished"></translation>
    </message>
    <message>
        <location filename="../../FacetonWorkbench/gui/pushpull.py" line="50"/>
        <source>Facetons: push/pull: drag a faceton with the left button (Esc to stop)</source>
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
        <location filename="../../FacetonWorkbench/gui/workbench.py" line="67"/>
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

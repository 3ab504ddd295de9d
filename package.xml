<?xml version="1.0" encoding="UTF-8" standalone="no" ?>
<package format="1" xmlns="https://wiki.freecad.org/Package_Metadata">
  <name>Faceton Workbench</name>
  <description>Sketch building massing with facetons: oriented points standing for planes, bounded against each other by the adaptive bounding algorithm, driven by a 6-DoF device, exported as solids and IFC.</description>
  <version>0.1.0</version>
  <date>2026-12-13</date>
  <maintainer email="faceton-workbench@users.noreply.invalid">Faceton Workbench developers</maintainer>
  <license file="LICENSE">LGPL-2.1-or-later</license>
  <icon>resources/icons/FacetonWorkbench.svg</icon>
  <depend>numpy</depend>
  <content>
    <workbench>
      <name>Facetons</name>
      <classname>FacetonWorkbench</classname>
      <subdirectory>./</subdirectory>
      <icon>resources/icons/FacetonWorkbench.svg</icon>
      <freecadmin>0.20.0</freecadmin>
      <pythonmin>3.8</pythonmin>
    </workbench>
  </content>
</package>

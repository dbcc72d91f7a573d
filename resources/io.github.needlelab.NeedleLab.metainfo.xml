<?xml version="1.0" encoding="UTF-8"?>
<component type="desktop-application">
  <id>io.github.needlelab.NeedleLab</id>
  <metadata_license>CC0-1.0</metadata_license>
  <name>NeedleLab</name>
  <summary>Simulate and steer bevel-tip biopsy needles</summary>
  <description>
    <p>
      NeedleLab simulates a bevel-tip needle that passes through a movable template into
      layered, strain-hardening tissue (a prostate phantom). Moving the needle base and the
      template reshapes the needle so that its tip reaches biopsy targets.
    </p>
    <p>
      Two resolved-rate controllers steer it: a data-driven one that learns the Jacobian with
      Broyden updates, and a mechanics-based one that takes the Jacobian from the model. Place
      targets on a phantom slice, step the controllers one move at a time, watch tip
      trajectories and the base and template inputs plotted live, run the twelve-target study,
      and export plots and data.
    </p>
  </description>
  <launchable type="desktop-id">needlelab.desktop</launchable>
  <categories>
    <category>Science</category>
    <category>MedicalSoftware</category>
  </categories>
  <keywords>
    <keyword>needle</keyword>
    <keyword>biopsy</keyword>
    <keyword>steering</keyword>
  </keywords>
  <provides>
    <binary>needlelab</binary>
  </provides>
  <content_rating type="oars-1.1"/>
  <releases>
    <release version="0.2.0" date="2026-12-15"/>
  </releases>
</component>

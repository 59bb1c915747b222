<!-- Shared by the three virtual mechanisms: visuals of the virtual elements. -->
<mujoco>
  <default>
    <default class="vm">
      <default class="terminal">
        <geom type="sphere" size="0.003" contype="0" conaffinity="0" group="1" rgba="0.1 0.8 0.2 1"/>
        <site type="sphere" size="0.002" group="1" rgba="0.1 0.8 0.2 1"/>
        <joint damping="0" armature="0" frictionloss="0"/>
      </default>
      <default class="template">
        <geom contype="0" conaffinity="0" group="1" rgba="0.9 0.6 0.2 0.3"/>
      </default>
      <default class="contractive">
        <tendon width="0.0008" rgba="0.9 0.1 0.1 1"/>
      </default>
      <default class="deadzone">
        <tendon rgba="0.5 0.5 0.5 0"/>
      </default>
    </default>
  </default>
</mujoco>

<!--
  Skeleton of the lateral_pinch virtual mechanism (box template). vmgrasp reads it with MjSpec,
  places the hand (included below) at the pre-grasp pose, and adds the template geom,
  the sliding terminals, the contractive tendons and their actuators, and the
  grasp-specific springs (see vmgrasp/mechanisms/lateral_pinch.py).

  The virtual hand has no gravity (compensated), no contacts (the virtual object is
  made of springs) and no joint damping, armature or friction loss (only the virtual
  elements shape the motion). Energy is computed so passivity can be checked.
-->
<mujoco model="vmgrasp_lateral_pinch">
  <include file="../models/shadow_hand/right_hand.xml"/>
  <include file="common_defaults.xml"/>
  <option timestep="0.002" integrator="implicitfast" gravity="0 0 0">
    <flag contact="disable" energy="enable" warmstart="enable"/>
  </option>
  <visual>
    <global offwidth="1280" offheight="960"/>
  </visual>
  <worldbody>
    <light pos="0 0 1.5" dir="0 0 -1" directional="true"/>
    <body name="template" childclass="vm"/>
  </worldbody>
</mujoco>

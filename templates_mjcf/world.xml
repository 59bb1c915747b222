<!--
  Skeleton of the physical world that judges a plan (vmgrasp/world.py fills it in): the
  real hand (included below) with contacts, passive joint losses and position servos,
  carried by a mocap "arm" through a weld; the real object, a free body; its support.
  Options follow the MuJoCo grasp benchmarks (DexGraspBench): implicitfast, elliptic
  friction cones, impratio 10.
-->
<mujoco model="vmgrasp_world">
  <include file="../models/shadow_hand/right_hand.xml"/>
  <option timestep="0.002" integrator="implicitfast" cone="elliptic" impratio="10" gravity="0 0 -9.81"/>
  <size memory="20M"/>
  <default>
    <default class="world">
      <default class="object">
        <geom condim="4" friction="1.0 0.005 0.0001" solref="0.005 1" solimp="0.95 0.99 0.001" rgba="0.9 0.6 0.2 1"/>
      </default>
      <default class="support">
        <geom condim="3" friction="0.5 0.005 0.0001" solref="0.005 1" solimp="0.95 0.99 0.001" rgba="0.5 0.5 0.55 1"/>
      </default>
    </default>
  </default>
  <worldbody>
    <light pos="0 0 1.5" dir="0 0 -1" directional="true"/>
  </worldbody>
</mujoco>

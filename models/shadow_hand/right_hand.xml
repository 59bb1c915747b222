<!--
  Right Shadow Dexterous Hand (E3M5 dimensions), written for vmgrasp from the published
  kinematic and inertial table (shared/reference/shadow_hand_kinematics.md).

  Units: metres, kilograms, radians. Frames: the palm frame has the fingers along +z, the
  palmar side towards -y and the thumb on +x. Joint names follow the real hand (rh_FFJ4 ...).

  Inertias are not in the table: each link's diagonal inertia is that of a solid cylinder
  (or box/sphere) of the listed mass with the size of its collision shape, about the
  listed centre of mass.

  Sites:
    rh_att_*  attracted points (one per finger phalanx, thumb middle and distal), on the
              bone axis of the link.
    rh_rep_*  repelled points (phalanges, fingertips, palm, thumb base), on the bone axis;
              the site's size is the radius of the link's skin around that point.
    rh_palm_ref  the grasp reference point (0, -0.035, 0.09) of the palm frame.

  Passive properties are those of the physical hand; vmgrasp's planner removes damping,
  armature and friction loss from its virtual copy.
-->
<mujoco model="shadow_hand_right">
  <compiler angle="radian" autolimits="true"/>

  <default>
    <default class="rh_hand">
      <joint damping="0.05" armature="0.0002" frictionloss="0.01"/>
      <geom contype="1" conaffinity="1" group="3" rgba="0.2 0.2 0.2 1"/>
      <site group="4" type="sphere"/>
      <default class="wrist">
        <joint damping="0.5"/>
      </default>
      <default class="collision">
        <geom condim="4" friction="1 0.005 0.0001" solref="0.005 1" solimp="0.95 0.99 0.001"/>
      </default>
      <default class="collision_pad">
        <geom condim="4" friction="1.2 0.005 0.0001" solref="0.005 1" solimp="0.95 0.99 0.001" rgba="0.3 0.3 0.3 1"/>
      </default>
      <default class="attracted">
        <site size="0.004" rgba="0.9 0.2 0.2 1"/>
      </default>
      <default class="repelled">
        <site size="0.009" rgba="0.2 0.3 0.9 0.3"/>
      </default>
    </default>
  </default>

  <worldbody>
    <body name="rh_forearm" childclass="rh_hand" quat="0 1 0 1">
      <inertial pos="0 0 0.09" mass="3.0" diaginertia="0.0138 0.0138 0.00744"/>
      <geom name="rh_forearm_c" class="collision" type="cylinder" size="0.04 0.08" pos="0 0 0.09"/>
      <body name="rh_wrist" pos="0.01 0 0.21301" quat="1 0 0 1">
        <inertial pos="0 0 0.01" mass="0.1" diaginertia="1.133e-05 1.133e-05 1.307e-05"/>
        <joint name="rh_WRJ2" class="wrist" axis="0 1 0" range="-0.523599 0.174533"/>
        <geom name="rh_wrist_c" class="collision" type="capsule" size="0.0135 0.015" pos="0 0 0.016" quat="0.707107 0 0.707107 0"/>
        <body name="rh_palm" pos="0 0 0.034">
          <inertial pos="0 0 0.035" mass="0.3" diaginertia="2.545e-04 3.362e-04 1.105e-04"/>
          <joint name="rh_WRJ1" class="wrist" axis="1 0 0" range="-0.698132 0.488692"/>
          <geom name="rh_palm_back_c" class="collision" type="box" size="0.031 0.0035 0.049" pos="0.011 0.0085 0.038"/>
          <geom name="rh_palm_front_c" class="collision" type="box" size="0.018 0.0085 0.049" pos="-0.002 -0.0035 0.038"/>
          <geom name="rh_palm_thenar_c" class="collision" type="box" size="0.012 0.0085 0.02" pos="0.029 -0.0035 0.067"/>
          <site name="rh_palm_ref" pos="0 -0.035 0.09" size="0.003" rgba="0 1 0 1"/>
          <site name="rh_rep_palm_low" class="repelled" pos="-0.002 -0.003 0.02" size="0.009"/>
          <site name="rh_rep_palm_mid" class="repelled" pos="-0.002 -0.003 0.05" size="0.009"/>
          <site name="rh_rep_palm_high" class="repelled" pos="0.005 -0.003 0.078" size="0.009"/>
          <site name="rh_rep_palm_thenar" class="repelled" pos="0.029 -0.003 0.06" size="0.009"/>
          <body name="rh_ffknuckle" pos="0.033 0 0.095">
            <inertial pos="0 0 0" mass="0.008" diaginertia="3.78e-07 3.78e-07 3.24e-07"/>
            <joint name="rh_FFJ4" axis="0 -1 0" range="-0.349066 0.349066"/>
            <geom name="rh_ffknuckle_c" class="collision" type="cylinder" size="0.009 0.009" quat="0.707107 0 0.707107 0"/>
            <body name="rh_ffproximal">
              <inertial pos="0 0 0.0225" mass="0.030" diaginertia="5.67e-06 5.67e-06 1.215e-06"/>
              <joint name="rh_FFJ3" axis="1 0 0" range="-0.261799 1.5708"/>
              <geom name="rh_ffproximal_c" class="collision" type="capsule" size="0.009" fromto="0 0 0.005 0 0 0.045"/>
              <site name="rh_att_ffproximal" class="attracted" pos="0 0 0.0225"/>
              <site name="rh_rep_ffproximal" class="repelled" pos="0 0 0.0225"/>
              <body name="rh_ffmiddle" pos="0 0 0.045">
                <inertial pos="0 0 0.0125" mass="0.017" diaginertia="1.23e-06 1.23e-06 6.885e-07"/>
                <joint name="rh_FFJ2" axis="1 0 0" range="0 1.5708"/>
                <geom name="rh_ffmiddle_c" class="collision" type="capsule" size="0.009" fromto="0 0 0 0 0 0.025"/>
                <site name="rh_att_ffmiddle" class="attracted" pos="0 0 0.0125"/>
                <site name="rh_rep_ffmiddle" class="repelled" pos="0 0 0.0125"/>
                <body name="rh_ffdistal" pos="0 0 0.025">
                  <inertial pos="0 0 0.0131" mass="0.013" diaginertia="9.671e-07 9.671e-07 4.696e-07"/>
                  <joint name="rh_FFJ1" axis="1 0 0" range="0 1.5708"/>
                  <geom name="rh_ffdistal_c" class="collision_pad" type="capsule" size="0.0085" fromto="0 0 0 0 0 0.0175"/>
                  <site name="rh_att_ffdistal" class="attracted" pos="0 0 0.0100"/>
                  <site name="rh_rep_ffdistal" class="repelled" pos="0 0 0.0100" size="0.0085"/>
                  <site name="rh_rep_fftip" class="repelled" pos="0 0 0.0175" size="0.0085"/>
                </body>
              </body>
            </body>
          </body>
          <body name="rh_mfknuckle" pos="0.011 0 0.099">
            <inertial pos="0 0 0" mass="0.008" diaginertia="3.78e-07 3.78e-07 3.24e-07"/>
            <joint name="rh_MFJ4" axis="0 -1 0" range="-0.349066 0.349066"/>
            <geom name="rh_mfknuckle_c" class="collision" type="cylinder" size="0.009 0.009" quat="0.707107 0 0.707107 0"/>
            <body name="rh_mfproximal">
              <inertial pos="0 0 0.0225" mass="0.030" diaginertia="5.67e-06 5.67e-06 1.215e-06"/>
              <joint name="rh_MFJ3" axis="1 0 0" range="-0.261799 1.5708"/>
              <geom name="rh_mfproximal_c" class="collision" type="capsule" size="0.009" fromto="0 0 0.005 0 0 0.045"/>
              <site name="rh_att_mfproximal" class="attracted" pos="0 0 0.0225"/>
              <site name="rh_rep_mfproximal" class="repelled" pos="0 0 0.0225"/>
              <body name="rh_mfmiddle" pos="0 0 0.045">
                <inertial pos="0 0 0.0125" mass="0.017" diaginertia="1.23e-06 1.23e-06 6.885e-07"/>
                <joint name="rh_MFJ2" axis="1 0 0" range="0 1.5708"/>
                <geom name="rh_mfmiddle_c" class="collision" type="capsule" size="0.009" fromto="0 0 0 0 0 0.025"/>
                <site name="rh_att_mfmiddle" class="attracted" pos="0 0 0.0125"/>
                <site name="rh_rep_mfmiddle" class="repelled" pos="0 0 0.0125"/>
                <body name="rh_mfdistal" pos="0 0 0.025">
                  <inertial pos="0 0 0.0131" mass="0.013" diaginertia="9.671e-07 9.671e-07 4.696e-07"/>
                  <joint name="rh_MFJ1" axis="1 0 0" range="0 1.5708"/>
                  <geom name="rh_mfdistal_c" class="collision_pad" type="capsule" size="0.0085" fromto="0 0 0 0 0 0.0175"/>
                  <site name="rh_att_mfdistal" class="attracted" pos="0 0 0.0100"/>
                  <site name="rh_rep_mfdistal" class="repelled" pos="0 0 0.0100" size="0.0085"/>
                  <site name="rh_rep_mftip" class="repelled" pos="0 0 0.0175" size="0.0085"/>
                </body>
              </body>
            </body>
          </body>
          <body name="rh_rfknuckle" pos="-0.011 0 0.095">
            <inertial pos="0 0 0" mass="0.008" diaginertia="3.78e-07 3.78e-07 3.24e-07"/>
            <joint name="rh_RFJ4" axis="0 1 0" range="-0.349066 0.349066"/>
            <geom name="rh_rfknuckle_c" class="collision" type="cylinder" size="0.009 0.009" quat="0.707107 0 0.707107 0"/>
            <body name="rh_rfproximal">
              <inertial pos="0 0 0.0225" mass="0.030" diaginertia="5.67e-06 5.67e-06 1.215e-06"/>
              <joint name="rh_RFJ3" axis="1 0 0" range="-0.261799 1.5708"/>
              <geom name="rh_rfproximal_c" class="collision" type="capsule" size="0.009" fromto="0 0 0.005 0 0 0.045"/>
              <site name="rh_att_rfproximal" class="attracted" pos="0 0 0.0225"/>
              <site name="rh_rep_rfproximal" class="repelled" pos="0 0 0.0225"/>
              <body name="rh_rfmiddle" pos="0 0 0.045">
                <inertial pos="0 0 0.0125" mass="0.017" diaginertia="1.23e-06 1.23e-06 6.885e-07"/>
                <joint name="rh_RFJ2" axis="1 0 0" range="0 1.5708"/>
                <geom name="rh_rfmiddle_c" class="collision" type="capsule" size="0.009" fromto="0 0 0 0 0 0.025"/>
                <site name="rh_att_rfmiddle" class="attracted" pos="0 0 0.0125"/>
                <site name="rh_rep_rfmiddle" class="repelled" pos="0 0 0.0125"/>
                <body name="rh_rfdistal" pos="0 0 0.025">
                  <inertial pos="0 0 0.0131" mass="0.013" diaginertia="9.671e-07 9.671e-07 4.696e-07"/>
                  <joint name="rh_RFJ1" axis="1 0 0" range="0 1.5708"/>
                  <geom name="rh_rfdistal_c" class="collision_pad" type="capsule" size="0.0085" fromto="0 0 0 0 0 0.0175"/>
                  <site name="rh_att_rfdistal" class="attracted" pos="0 0 0.0100"/>
                  <site name="rh_rep_rfdistal" class="repelled" pos="0 0 0.0100" size="0.0085"/>
                  <site name="rh_rep_rftip" class="repelled" pos="0 0 0.0175" size="0.0085"/>
                </body>
              </body>
            </body>
          </body>
          <body name="rh_lfmetacarpal" pos="-0.033 0 0.02071">
            <inertial pos="0 0 0.04" mass="0.030" diaginertia="7.69e-06 7.46e-06 2.65e-06"/>
            <joint name="rh_LFJ5" axis="0.573576 0 0.819152" range="0 0.785398"/>
            <geom name="rh_lfmetacarpal_c" class="collision" type="box" size="0.011 0.012 0.025" pos="0.002 0 0.033"/>
            <site name="rh_rep_lfmetacarpal" class="repelled" pos="0.002 0 0.04" size="0.012"/>
            <body name="rh_lfknuckle" pos="0 0 0.06579">
              <inertial pos="0 0 0" mass="0.008" diaginertia="3.78e-07 3.78e-07 3.24e-07"/>
              <joint name="rh_LFJ4" axis="0 1 0" range="-0.349066 0.349066"/>
              <geom name="rh_lfknuckle_c" class="collision" type="cylinder" size="0.009 0.009" quat="0.707107 0 0.707107 0"/>
              <body name="rh_lfproximal">
                <inertial pos="0 0 0.0225" mass="0.030" diaginertia="5.67e-06 5.67e-06 1.215e-06"/>
                <joint name="rh_LFJ3" axis="1 0 0" range="-0.261799 1.5708"/>
                <geom name="rh_lfproximal_c" class="collision" type="capsule" size="0.009" fromto="0 0 0.005 0 0 0.045"/>
                <site name="rh_att_lfproximal" class="attracted" pos="0 0 0.0225"/>
                <site name="rh_rep_lfproximal" class="repelled" pos="0 0 0.0225"/>
                <body name="rh_lfmiddle" pos="0 0 0.045">
                  <inertial pos="0 0 0.0125" mass="0.017" diaginertia="1.23e-06 1.23e-06 6.885e-07"/>
                  <joint name="rh_LFJ2" axis="1 0 0" range="0 1.5708"/>
                  <geom name="rh_lfmiddle_c" class="collision" type="capsule" size="0.009" fromto="0 0 0 0 0 0.025"/>
                  <site name="rh_att_lfmiddle" class="attracted" pos="0 0 0.0125"/>
                  <site name="rh_rep_lfmiddle" class="repelled" pos="0 0 0.0125"/>
                  <body name="rh_lfdistal" pos="0 0 0.025">
                    <inertial pos="0 0 0.0131" mass="0.013" diaginertia="9.671e-07 9.671e-07 4.696e-07"/>
                    <joint name="rh_LFJ1" axis="1 0 0" range="0 1.5708"/>
                    <geom name="rh_lfdistal_c" class="collision_pad" type="capsule" size="0.0085" fromto="0 0 0 0 0 0.0175"/>
                    <site name="rh_att_lfdistal" class="attracted" pos="0 0 0.0100"/>
                    <site name="rh_rep_lfdistal" class="repelled" pos="0 0 0.0100" size="0.0085"/>
                    <site name="rh_rep_lftip" class="repelled" pos="0 0 0.0175" size="0.0085"/>
                  </body>
                </body>
              </body>
            </body>
          </body>
          <body name="rh_thbase" pos="0.034 -0.00858 0.029" quat="0.92388 0 0.382683 0">
            <inertial pos="0 0 0" mass="0.010" diaginertia="6.76e-07 6.76e-07 6.76e-07"/>
            <joint name="rh_THJ5" axis="0 0 -1" range="-1.0472 1.0472"/>
            <geom name="rh_thbase_c" class="collision" type="sphere" size="0.013"/>
            <site name="rh_rep_thbase" class="repelled" pos="0 0 0" size="0.013"/>
            <body name="rh_thproximal">
              <inertial pos="0 0 0.019" mass="0.040" diaginertia="5.916e-06 5.916e-06 2.205e-06"/>
              <joint name="rh_THJ4" axis="1 0 0" range="0 1.22173"/>
              <geom name="rh_thproximal_c" class="collision" type="capsule" size="0.0105" fromto="0 0 0.011 0 0 0.029"/>
              <site name="rh_rep_thproximal" class="repelled" pos="0 0 0.02" size="0.0105"/>
              <body name="rh_thhub" pos="0 0 0.038">
                <inertial pos="0 0 0" mass="0.005" diaginertia="2.42e-07 2.42e-07 2.42e-07"/>
                <joint name="rh_THJ3" axis="1 0 0" range="-0.20944 0.20944"/>
                <geom name="rh_thhub_c" class="collision" type="sphere" size="0.011"/>
                <body name="rh_thmiddle">
                  <inertial pos="0 0 0.016" mass="0.020" diaginertia="2.112e-06 2.112e-06 8.1e-07"/>
                  <joint name="rh_THJ2" axis="0 -1 0" range="-0.698132 0.698132"/>
                  <geom name="rh_thmiddle_c" class="collision" type="capsule" size="0.009" fromto="0 0 0.003 0 0 0.021"/>
                  <geom name="rh_thmiddle_tip_c" class="collision" type="sphere" size="0.01" pos="0 0 0.03"/>
                  <site name="rh_att_thmiddle" class="attracted" pos="0 0 0.016"/>
                  <site name="rh_rep_thmiddle" class="repelled" pos="0 0 0.016" size="0.009"/>
                  <body name="rh_thdistal" pos="0 0 0.032" quat="1 0 0 -1">
                    <inertial pos="0 0 0.0146" mass="0.017" diaginertia="1.455e-06 1.455e-06 7.671e-07"/>
                    <joint name="rh_THJ1" axis="1 0 0" range="-0.261799 1.5708"/>
                    <geom name="rh_thdistal_c" class="collision_pad" type="capsule" size="0.0095" fromto="0 0 0 0 0 0.018"/>
                    <site name="rh_att_thdistal" class="attracted" pos="0 0 0.0110"/>
                    <site name="rh_rep_thdistal" class="repelled" pos="0 0 0.0100" size="0.0095"/>
                    <site name="rh_rep_thtip" class="repelled" pos="0 0 0.018" size="0.0095"/>
                  </body>
                </body>
              </body>
            </body>
          </body>
        </body>
      </body>
    </body>
  </worldbody>

  <!-- Links that overlap at the joints without being parent and child. -->
  <contact>
    <exclude body1="rh_palm" body2="rh_ffproximal"/>
    <exclude body1="rh_palm" body2="rh_mfproximal"/>
    <exclude body1="rh_palm" body2="rh_rfproximal"/>
    <exclude body1="rh_lfmetacarpal" body2="rh_lfproximal"/>
    <exclude body1="rh_palm" body2="rh_thproximal"/>
    <exclude body1="rh_thbase" body2="rh_thhub"/>
    <exclude body1="rh_thproximal" body2="rh_thmiddle"/>
    <exclude body1="rh_thhub" body2="rh_thdistal"/>
  </contact>
</mujoco>

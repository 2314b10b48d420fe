<?xml version="1.0"?>
<!--
  Phantom Premium haptic arm (the slave of thesis chapter 3), modelled as a serial arm with
  three revolute joints: base yaw (about z), shoulder pitch and elbow pitch (about the
  turret's y axis). Gravity acts along -z; its controller compensates it.

  The thesis gives no masses, lengths or limits (SPEC §8). Every value below is ASSUMED,
  plausible for a Phantom Premium 1.5 (about 0.38 x 0.27 x 0.19 m of workspace):
    - base 1.0 m to the side of the master's play area centre, 0.25 m behind the slave's
      play area centre (world x = 1.0, y = -0.25), shoulder at z = 0;
    - turret 0.20 kg; upper arm 0.21 m, 0.12 kg; forearm 0.21 m, 0.08 kg (uniform rods);
    - stylus and electromagnet coil 0.03 kg at the forearm tip;
    - joint viscous damping 0.005 N m s/rad; effort limit 10 N m; ranges -pi..pi.
  The slave's play plane is z = -0.10 m (see diagrams/ch3_pick_and_place.yaml).
-->
<robot name="phantom_premium">
  <link name="phantom_base">
    <visual>
      <origin xyz="0 0 -0.05"/>
      <geometry><box size="0.12 0.12 0.1"/></geometry>
      <material name="dark"><color rgba="0.25 0.25 0.25 1"/></material>
    </visual>
  </link>
  <joint name="phantom_base_weld" type="fixed">
    <parent link="world"/>
    <child link="phantom_base"/>
    <origin xyz="1.0 -0.25 0"/>
  </joint>

  <link name="turret">
    <inertial>
      <mass value="0.2"/>
      <inertia ixx="2e-4" ixy="0" ixz="0" iyy="2e-4" iyz="0" izz="2e-4"/>
    </inertial>
    <visual>
      <geometry><cylinder radius="0.03" length="0.04"/></geometry>
      <material name="grey"><color rgba="0.5 0.5 0.5 1"/></material>
    </visual>
  </link>
  <joint name="yaw" type="revolute">
    <parent link="phantom_base"/>
    <child link="turret"/>
    <axis xyz="0 0 1"/>
    <limit lower="-3.14159" upper="3.14159" effort="10" velocity="20"/>
    <dynamics damping="0.005"/>
  </joint>

  <link name="upper_arm">
    <inertial>
      <origin xyz="0.105 0 0"/>
      <mass value="0.12"/>
      <inertia ixx="1e-5" ixy="0" ixz="0" iyy="4.41e-4" iyz="0" izz="4.41e-4"/>
    </inertial>
    <visual>
      <origin xyz="0.105 0 0"/>
      <geometry><box size="0.21 0.015 0.015"/></geometry>
      <material name="silver"><color rgba="0.75 0.75 0.8 1"/></material>
    </visual>
  </link>
  <joint name="shoulder" type="revolute">
    <parent link="turret"/>
    <child link="upper_arm"/>
    <axis xyz="0 1 0"/>
    <limit lower="-3.14159" upper="3.14159" effort="10" velocity="20"/>
    <dynamics damping="0.005"/>
  </joint>

  <link name="forearm">
    <inertial>
      <origin xyz="0.105 0 0"/>
      <mass value="0.08"/>
      <inertia ixx="1e-5" ixy="0" ixz="0" iyy="2.94e-4" iyz="0" izz="2.94e-4"/>
    </inertial>
    <visual>
      <origin xyz="0.105 0 0"/>
      <geometry><box size="0.21 0.012 0.012"/></geometry>
      <material name="silver"><color rgba="0.75 0.75 0.8 1"/></material>
    </visual>
  </link>
  <joint name="elbow" type="revolute">
    <parent link="upper_arm"/>
    <child link="forearm"/>
    <origin xyz="0.21 0 0"/>
    <axis xyz="0 1 0"/>
    <limit lower="-3.14159" upper="3.14159" effort="10" velocity="20"/>
    <dynamics damping="0.005"/>
  </joint>

  <link name="stylus">
    <inertial>
      <mass value="0.03"/>
      <inertia ixx="1e-6" ixy="0" ixz="0" iyy="1e-6" iyz="0" izz="1e-6"/>
    </inertial>
    <visual>
      <geometry><sphere radius="0.012"/></geometry>
      <material name="copper"><color rgba="0.8 0.45 0.2 1"/></material>
    </visual>
  </link>
  <joint name="stylus_weld" type="fixed">
    <parent link="forearm"/>
    <child link="stylus"/>
    <origin xyz="0.21 0 0"/>
  </joint>

  <transmission type="SimpleTransmission" name="yaw_transmission">
    <actuator name="yaw_motor"/>
    <joint name="yaw"/>
    <mechanicalReduction>1</mechanicalReduction>
  </transmission>
  <transmission type="SimpleTransmission" name="shoulder_transmission">
    <actuator name="shoulder_motor"/>
    <joint name="shoulder"/>
    <mechanicalReduction>1</mechanicalReduction>
  </transmission>
  <transmission type="SimpleTransmission" name="elbow_transmission">
    <actuator name="elbow_motor"/>
    <joint name="elbow"/>
    <mechanicalReduction>1</mechanicalReduction>
  </transmission>
</robot>

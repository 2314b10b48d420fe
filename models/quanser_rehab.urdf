<?xml version="1.0"?>
<!--
  Quanser rehabilitation robot, modelled as a planar two-link end-effector robot moving in
  the horizontal x-y plane (gravity along -z does no work on its joints).

  The thesis gives no masses, lengths or limits for this robot (SPEC §8). Every value below
  is ASSUMED, chosen to be plausible for a table-top rehabilitation robot whose handle
  covers a 0.4 m x 0.25 m play area:
    - base 0.45 m behind the play area centre (world origin);
    - upper link 0.35 m, 1.2 kg (uniform rod); fore link 0.35 m, 0.8 kg (uniform rod);
    - handle 0.3 kg at the fore link tip (sphere of radius 0.02 m);
    - joint viscous damping 0.1 N m s/rad; joint effort limit 30 N m;
    - joint range: shoulder -pi..pi, elbow 0.05..3.05 rad (elbow stays on one side).
  The controllers in lfd_drake work in task space and do not depend on these values.
-->
<robot name="quanser_rehab">
  <link name="base">
    <visual>
      <geometry><cylinder radius="0.04" length="0.04"/></geometry>
      <material name="grey"><color rgba="0.4 0.4 0.4 1"/></material>
    </visual>
  </link>
  <joint name="base_weld" type="fixed">
    <parent link="world"/>
    <child link="base"/>
    <origin xyz="0 -0.45 0"/>
  </joint>

  <link name="upper_link">
    <inertial>
      <origin xyz="0.175 0 0"/>
      <mass value="1.2"/>
      <inertia ixx="1e-4" ixy="0" ixz="0" iyy="0.01225" iyz="0" izz="0.01225"/>
    </inertial>
    <visual>
      <origin xyz="0.175 0 0.02"/>
      <geometry><box size="0.35 0.03 0.02"/></geometry>
      <material name="blue"><color rgba="0.2 0.35 0.8 1"/></material>
    </visual>
  </link>
  <joint name="shoulder" type="revolute">
    <parent link="base"/>
    <child link="upper_link"/>
    <axis xyz="0 0 1"/>
    <limit lower="-3.14159" upper="3.14159" effort="30" velocity="10"/>
    <dynamics damping="0.1"/>
  </joint>

  <link name="fore_link">
    <inertial>
      <origin xyz="0.175 0 0"/>
      <mass value="0.8"/>
      <inertia ixx="1e-4" ixy="0" ixz="0" iyy="0.00817" iyz="0" izz="0.00817"/>
    </inertial>
    <visual>
      <origin xyz="0.175 0 0.04"/>
      <geometry><box size="0.35 0.025 0.02"/></geometry>
      <material name="lightblue"><color rgba="0.4 0.6 0.95 1"/></material>
    </visual>
  </link>
  <joint name="elbow" type="revolute">
    <parent link="upper_link"/>
    <child link="fore_link"/>
    <origin xyz="0.35 0 0"/>
    <axis xyz="0 0 1"/>
    <limit lower="0.05" upper="3.05" effort="30" velocity="10"/>
    <dynamics damping="0.1"/>
  </joint>

  <link name="handle">
    <inertial>
      <mass value="0.3"/>
      <inertia ixx="4.8e-5" ixy="0" ixz="0" iyy="4.8e-5" iyz="0" izz="4.8e-5"/>
    </inertial>
    <visual>
      <origin xyz="0 0 0.06"/>
      <geometry><cylinder radius="0.02" length="0.04"/></geometry>
      <material name="orange"><color rgba="0.95 0.55 0.1 1"/></material>
    </visual>
  </link>
  <joint name="handle_weld" type="fixed">
    <parent link="fore_link"/>
    <child link="handle"/>
    <origin xyz="0.35 0 0"/>
  </joint>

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

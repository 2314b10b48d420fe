<?xml version="1.0"?>
<!-- A planar two-link arm that is not shipped, for the tests: other names, link lengths
     (0.42 m, 0.33 m), masses and base (x 0.05, y -0.5, z 0.1, yawed 0.3 rad) than the
     Quanser's; its end-effector frame is "tool". -->
<robot name="table_arm">
  <link name="pedestal"/>
  <joint name="bolted" type="fixed">
    <parent link="world"/><child link="pedestal"/><origin xyz="0.05 -0.5 0.1" rpy="0 0 0.3"/>
  </joint>
  <link name="arm">
    <inertial><origin xyz="0.21 0 0"/><mass value="1.0"/>
      <inertia ixx="1e-4" ixy="0" ixz="0" iyy="0.0147" iyz="0" izz="0.0147"/></inertial>
  </link>
  <joint name="j1" type="revolute">
    <parent link="pedestal"/><child link="arm"/><axis xyz="0 0 1"/>
    <limit lower="-3.14" upper="3.14" effort="30" velocity="10"/><dynamics damping="0.1"/>
  </joint>
  <link name="forearm">
    <inertial><origin xyz="0.165 0 0"/><mass value="0.6"/>
      <inertia ixx="1e-4" ixy="0" ixz="0" iyy="0.0054" iyz="0" izz="0.0054"/></inertial>
  </link>
  <joint name="j2" type="revolute">
    <parent link="arm"/><child link="forearm"/><origin xyz="0.42 0 0"/><axis xyz="0 0 1"/>
    <limit lower="0.05" upper="3.05" effort="30" velocity="10"/><dynamics damping="0.1"/>
  </joint>
  <link name="grip"><inertial><mass value="0.2"/>
    <inertia ixx="3e-5" ixy="0" ixz="0" iyy="3e-5" iyz="0" izz="3e-5"/></inertial></link>
  <joint name="grip_weld" type="fixed">
    <parent link="forearm"/><child link="grip"/><origin xyz="0.33 0 0"/>
  </joint>
  <frame name="tool" link="grip" xyz="0 0 0"/>
  <transmission type="SimpleTransmission" name="t1">
    <actuator name="m1"/><joint name="j1"/><mechanicalReduction>1</mechanicalReduction>
  </transmission>
  <transmission type="SimpleTransmission" name="t2">
    <actuator name="m2"/><joint name="j2"/><mechanicalReduction>1</mechanicalReduction>
  </transmission>
</robot>

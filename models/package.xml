<?xml version="1.0"?>
<!-- Makes the robot models loadable as package://lfd_drake/<file> through a Drake PackageMap. -->
<package format="2">
  <name>lfd_drake</name>
  <version>0.1.0</version>
  <description>Robot models of lfd_drake (the Quanser rehabilitation robot, the Phantom Premium)</description>
  <maintainer email="none@example.com">lfd_drake</maintainer>
  <license>BSD-3-Clause</license>
</package>

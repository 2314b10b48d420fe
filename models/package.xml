<?xml version="1.0"?>
<!-- The robot models as the Drake package lfd_drake: a PackageMap with this file resolves
     package://lfd_drake/quanser_rehab.urdf (see lfd_drake/resources.py). -->
<package format="2">
  <name>lfd_drake</name>
  <version>0.1.0</version>
  <description>The robot models of lfd_drake: the Quanser rehabilitation robot and the Phantom Premium</description>
  <license>BSD-3-Clause</license>
</package>

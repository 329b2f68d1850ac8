<?xml version="1.0"?>
<!-- Inertial macros. A segment hangs along -z of its link frame from the joint at the origin. -->
<robot xmlns:xacro="http://www.ros.org/wiki/xacro">

  <!-- A leg segment of mass m and length L, its centre of mass at com*L below the joint, its
       radius of gyration about the centre of mass gyr*L (sagittal and frontal axes) and
       gyr_long*L (longitudinal axis). com=1, gyr=0, gyr_long=0 is the paper's point mass at the
       segment's end: the inertia tensor is then exactly zero. -->
  <xacro:macro name="segment_inertial" params="mass length com gyr gyr_long">
    <inertial>
      <origin xyz="0 0 ${-com * length}" rpy="0 0 0"/>
      <mass value="${mass}"/>
      <inertia ixx="${mass * (gyr * length)**2}" ixy="0" ixz="0"
               iyy="${mass * (gyr * length)**2}" iyz="0"
               izz="${mass * (gyr_long * length)**2}"/>
    </inertial>
  </xacro:macro>

  <!-- A body of mass m whose centre of mass is the link origin, with moment of inertia J about
       every axis through it (J=0: a point mass). -->
  <xacro:macro name="body_inertial" params="mass inertia">
    <inertial>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <mass value="${mass}"/>
      <inertia ixx="${inertia}" ixy="0" ixz="0" iyy="${inertia}" iyz="0" izz="${inertia}"/>
    </inertial>
  </xacro:macro>

</robot>

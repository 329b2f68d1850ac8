<?xml version="1.0"?>
<!-- Colours of the builtin models: the two legs must be told apart in the 3D playback. -->
<robot xmlns:xacro="http://www.ros.org/wiki/xacro">
  <material name="hip_grey"><color rgba="0.55 0.57 0.60 1"/></material>
  <material name="leg_a_blue"><color rgba="0.12 0.47 0.71 1"/></material>
  <material name="leg_b_orange"><color rgba="1.00 0.50 0.05 1"/></material>
  <material name="mass_dark"><color rgba="0.15 0.15 0.18 1"/></material>
  <material name="joint_red"><color rgba="0.84 0.15 0.16 1"/></material>
</robot>

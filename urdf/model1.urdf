<?xml version="1.0" ?>
<!-- Rendered by exochain from its xacro source; edit the .urdf.xacro, not this. -->
<robot name="model1">
  <material name="hip_grey">
    <color rgba="0.55 0.57 0.60 1"/>
  </material>
  <material name="leg_a_blue">
    <color rgba="0.12 0.47 0.71 1"/>
  </material>
  <material name="leg_b_orange">
    <color rgba="1.00 0.50 0.05 1"/>
  </material>
  <material name="mass_dark">
    <color rgba="0.15 0.15 0.18 1"/>
  </material>
  <material name="joint_red">
    <color rgba="0.84 0.15 0.16 1"/>
  </material>
  <link name="world"/>
  <joint name="base_x" type="prismatic">
    <parent link="world"/>
    <child link="hip"/>
    <origin rpy="0 0 0" xyz="0 0 0"/>
    <axis xyz="-1 0 0"/>
    <limit effort="1e6" lower="-5" upper="5" velocity="1e3"/>
    <dynamics damping="0.0" friction="0"/>
  </joint>
  <link name="hip">
    <inertial>
      <origin rpy="0 0 0" xyz="0 0 0"/>
      <mass value="45.21"/>
      <inertia ixx="1.8084" ixy="0" ixz="0" iyy="1.8084" iyz="0" izz="1.8084"/>
    </inertial>
    <visual>
      <origin rpy="0 0 0" xyz="0 0 0.06"/>
      <geometry>
        <box size="0.16 0.28 0.14"/>
      </geometry>
      <material name="hip_grey"/>
    </visual>
  </link>
  <joint name="hip_a" type="revolute">
    <parent link="hip"/>
    <child link="leg_a"/>
    <origin rpy="0 0 0" xyz="0 0.1 0"/>
    <axis xyz="0 -1 0"/>
    <limit effort="1e6" lower="-6.283185307179586" upper="6.283185307179586" velocity="1e3"/>
    <dynamics damping="0" friction="0"/>
  </joint>
  <link name="leg_a">
    <inertial>
      <origin rpy="0 0 0" xyz="0 0 -0.929"/>
      <mass value="14.895"/>
      <inertia ixx="0.0" ixy="0" ixz="0" iyy="0.0" iyz="0" izz="0.0"/>
    </inertial>
    <visual>
      <origin rpy="0 0 0" xyz="0 0 -0.4645"/>
      <geometry>
        <cylinder length="0.929" radius="0.03"/>
      </geometry>
      <material name="leg_a_blue"/>
    </visual>
    <visual>
      <origin rpy="0 0 0" xyz="0 0 -0.929"/>
      <geometry>
        <sphere radius="0.066"/>
      </geometry>
      <material name="mass_dark"/>
    </visual>
    <visual>
      <origin rpy="1.5707963267948966 0 0" xyz="0 0 0"/>
      <geometry>
        <cylinder length="0.12" radius="0.048"/>
      </geometry>
      <material name="joint_red"/>
    </visual>
  </link>
  <joint name="hip_b" type="revolute">
    <parent link="hip"/>
    <child link="leg_b"/>
    <origin rpy="0 0 0" xyz="0 -0.1 0"/>
    <axis xyz="0 -1 0"/>
    <limit effort="1e6" lower="-6.283185307179586" upper="6.283185307179586" velocity="1e3"/>
    <dynamics damping="0" friction="0"/>
  </joint>
  <link name="leg_b">
    <inertial>
      <origin rpy="0 0 0" xyz="0 0 -0.929"/>
      <mass value="14.895"/>
      <inertia ixx="0.0" ixy="0" ixz="0" iyy="0.0" iyz="0" izz="0.0"/>
    </inertial>
    <visual>
      <origin rpy="0 0 0" xyz="0 0 -0.4645"/>
      <geometry>
        <cylinder length="0.929" radius="0.03"/>
      </geometry>
      <material name="leg_b_orange"/>
    </visual>
    <visual>
      <origin rpy="0 0 0" xyz="0 0 -0.929"/>
      <geometry>
        <sphere radius="0.066"/>
      </geometry>
      <material name="mass_dark"/>
    </visual>
    <visual>
      <origin rpy="1.5707963267948966 0 0" xyz="0 0 0"/>
      <geometry>
        <cylinder length="0.12" radius="0.048"/>
      </geometry>
      <material name="joint_red"/>
    </visual>
  </link>
  <!-- exochain's passive elements and coordinate names; other URDF parsers ignore this element. -->
  <exochain>
    <coordinate joint="base_x" name="x"/>
    <coordinate joint="hip_a" name="phi1"/>
    <coordinate joint="hip_b" name="phi2"/>
    <spring joint="base_x" stiffness="0.0"/>
    <absolute_damper coefficient="0.0" joint="hip_a"/>
    <absolute_damper coefficient="0.0" joint="hip_b"/>
  </exochain>
</robot>

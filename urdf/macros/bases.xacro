<?xml version="1.0"?>
<!-- Base macros. The paper puts the hip at (-x, 0) (eq 1) or (-x, -y) (eq 14): the prismatic axes
     are -x and -z, so that the joint values are the paper's x and y. -->
<robot xmlns:xacro="http://www.ros.org/wiki/xacro">

  <xacro:macro name="hip_visual" params="width">
    <visual>
      <origin xyz="0 0 0.06" rpy="0 0 0"/>
      <geometry><box size="0.16 ${width + 0.08} 0.14"/></geometry>
      <material name="hip_grey"/>
    </visual>
  </xacro:macro>

  <!-- Horizontally sliding hip (model 1 and 2): one prismatic joint `base_x`. The hip never
       turns, so its moment of inertia does not enter the dynamics; it is that of a 0.2 m
       radius of gyration so that every parser (MuJoCo's too) sees a physical body. -->
  <xacro:macro name="slider_base" params="mass damping width">
    <link name="world"/>
    <joint name="base_x" type="prismatic">
      <parent link="world"/>
      <child link="hip"/>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <axis xyz="-1 0 0"/>
      <limit lower="-5" upper="5" effort="1e6" velocity="1e3"/>
      <dynamics damping="${damping}" friction="0"/>
    </joint>
    <link name="hip">
      <xacro:body_inertial mass="${mass}" inertia="${mass * 0.04}"/>
      <xacro:hip_visual width="${width}"/>
    </link>
  </xacro:macro>

  <!-- Planar hip (model 3): x, y translation and rotation phi, in this order. The carriages
       between the joints carry `carriage_mass` each (the paper: 0, so the whole base mass m0 and
       inertia J sit on `hip`; parsers that refuse massless moving bodies, MuJoCo's, need > 0). -->
  <xacro:macro name="planar_base" params="mass inertia k_x k_y k_phi width carriage_mass">
    <link name="world"/>
    <joint name="base_x" type="prismatic">
      <parent link="world"/>
      <child link="base_x_link"/>
      <axis xyz="-1 0 0"/>
      <limit lower="-5" upper="5" effort="1e6" velocity="1e3"/>
      <dynamics damping="${k_x}" friction="0"/>
    </joint>
    <link name="base_x_link">
      <xacro:body_inertial mass="${carriage_mass}" inertia="${carriage_mass * 0.01}"/>
    </link>
    <joint name="base_y" type="prismatic">
      <parent link="base_x_link"/>
      <child link="base_y_link"/>
      <axis xyz="0 0 -1"/>
      <limit lower="-5" upper="5" effort="1e6" velocity="1e3"/>
      <dynamics damping="${k_y}" friction="0"/>
    </joint>
    <link name="base_y_link">
      <xacro:body_inertial mass="${carriage_mass}" inertia="${carriage_mass * 0.01}"/>
    </link>
    <joint name="base_phi" type="revolute">
      <parent link="base_y_link"/>
      <child link="hip"/>
      <axis xyz="0 -1 0"/>
      <limit lower="${-pi}" upper="${pi}" effort="1e6" velocity="1e3"/>
      <dynamics damping="${k_phi}" friction="0"/>
    </joint>
    <link name="hip">
      <xacro:body_inertial mass="${mass}" inertia="${inertia}"/>
      <xacro:hip_visual width="${width}"/>
    </link>
  </xacro:macro>
</robot>

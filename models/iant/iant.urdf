<?xml version="1.0"?>
<!-- The iAnt: a small differential-drive foraging robot (see README.md for every
     dimension and where it comes from). Frames: base_link sits at the midpoint of
     the wheel axis, x forward, y left, z up; the floor is at z = -0.04 (wheel radius).
     camera_link follows the ROS camera-link convention: +x is the optical axis
     (pitched down here), +y is the image's left, +z the image's up (robot forward). -->
<robot name="iant">
  <material name="chassis_blue"><color rgba="0.15 0.35 0.75 1"/></material>
  <material name="tyre_black"><color rgba="0.08 0.08 0.08 1"/></material>
  <material name="caster_grey"><color rgba="0.6 0.6 0.6 1"/></material>
  <material name="camera_dark"><color rgba="0.2 0.2 0.2 1"/></material>
  <material name="gripper_orange"><color rgba="0.95 0.55 0.1 1"/></material>

  <link name="base_link">
    <inertial>
      <origin xyz="-0.02 0 0.03" rpy="0 0 0"/>
      <mass value="1.6"/>
      <!-- solid box 0.24 x 0.18 x 0.06 m: m (b^2 + c^2) / 12 -->
      <inertia ixx="0.00480" ixy="0" ixz="0" iyy="0.00816" iyz="0" izz="0.01200"/>
    </inertial>
    <visual>
      <origin xyz="-0.02 0 0.03" rpy="0 0 0"/>
      <geometry><mesh filename="meshes/chassis.obj"/></geometry>
      <material name="chassis_blue"/>
    </visual>
    <collision>
      <origin xyz="-0.02 0 0.03" rpy="0 0 0"/>
      <geometry><box size="0.24 0.18 0.06"/></geometry>
    </collision>
  </link>

  <link name="left_wheel">
    <inertial>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <mass value="0.1"/>
      <!-- solid cylinder r = 0.04, h = 0.025 along y: iyy = m r^2 / 2, others m (3 r^2 + h^2) / 12 -->
      <inertia ixx="0.0000452" ixy="0" ixz="0" iyy="0.0000800" iyz="0" izz="0.0000452"/>
    </inertial>
    <visual>
      <origin xyz="0 0 0" rpy="1.5707963267948966 0 0"/>
      <geometry><cylinder radius="0.04" length="0.025"/></geometry>
      <material name="tyre_black"/>
    </visual>
    <collision>
      <origin xyz="0 0 0" rpy="1.5707963267948966 0 0"/>
      <geometry><cylinder radius="0.04" length="0.025"/></geometry>
    </collision>
  </link>

  <link name="right_wheel">
    <inertial>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <mass value="0.1"/>
      <inertia ixx="0.0000452" ixy="0" ixz="0" iyy="0.0000800" iyz="0" izz="0.0000452"/>
    </inertial>
    <visual>
      <origin xyz="0 0 0" rpy="1.5707963267948966 0 0"/>
      <geometry><cylinder radius="0.04" length="0.025"/></geometry>
      <material name="tyre_black"/>
    </visual>
    <collision>
      <origin xyz="0 0 0" rpy="1.5707963267948966 0 0"/>
      <geometry><cylinder radius="0.04" length="0.025"/></geometry>
    </collision>
  </link>

  <link name="caster">
    <inertial>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <mass value="0.05"/>
      <!-- solid sphere r = 0.02: 2 m r^2 / 5 -->
      <inertia ixx="0.000008" ixy="0" ixz="0" iyy="0.000008" iyz="0" izz="0.000008"/>
    </inertial>
    <visual>
      <geometry><sphere radius="0.02"/></geometry>
      <material name="caster_grey"/>
    </visual>
    <collision>
      <geometry><sphere radius="0.02"/></geometry>
    </collision>
  </link>

  <link name="camera_mast">
    <inertial>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <mass value="0.05"/>
      <!-- thin rod 0.1 m: m L^2 / 12 about x and y -->
      <inertia ixx="0.0000417" ixy="0" ixz="0" iyy="0.0000417" iyz="0" izz="0.000001"/>
    </inertial>
    <visual>
      <geometry><cylinder radius="0.008" length="0.1"/></geometry>
      <material name="camera_dark"/>
    </visual>
    <!-- the arm that holds the camera 0.15 m ahead of the mast -->
    <visual>
      <origin xyz="0.075 0 0.055" rpy="0 0 0"/>
      <geometry><box size="0.16 0.02 0.01"/></geometry>
      <material name="camera_dark"/>
    </visual>
  </link>

  <link name="camera_link">
    <inertial>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <mass value="0.03"/>
      <!-- 0.03 x 0.05 x 0.05 m camera body (a phone-class camera module), solid box -->
      <inertia ixx="0.0000125" ixy="0" ixz="0" iyy="0.0000085" iyz="0" izz="0.0000085"/>
    </inertial>
    <visual>
      <!-- the body sits behind the lens (-x), so the camera never sees itself -->
      <origin xyz="-0.016 0 0" rpy="0 0 0"/>
      <geometry><box size="0.03 0.05 0.05"/></geometry>
      <material name="camera_dark"/>
    </visual>
  </link>

  <link name="carry_point">
    <visual>
      <origin xyz="-0.03 0 0.01" rpy="0 0 0"/>
      <geometry><box size="0.04 0.08 0.01"/></geometry>
      <material name="gripper_orange"/>
    </visual>
  </link>

  <joint name="left_wheel_joint" type="continuous">
    <parent link="base_link"/>
    <child link="left_wheel"/>
    <origin xyz="0 0.105 0" rpy="0 0 0"/>
    <axis xyz="0 1 0"/>
    <limit effort="0.6" velocity="15.0"/>
    <dynamics damping="0.0" friction="0.0"/>
  </joint>

  <joint name="right_wheel_joint" type="continuous">
    <parent link="base_link"/>
    <child link="right_wheel"/>
    <origin xyz="0 -0.105 0" rpy="0 0 0"/>
    <axis xyz="0 1 0"/>
    <limit effort="0.6" velocity="15.0"/>
    <dynamics damping="0.0" friction="0.0"/>
  </joint>

  <joint name="caster_joint" type="fixed">
    <parent link="base_link"/>
    <child link="caster"/>
    <origin xyz="-0.12 0 -0.02" rpy="0 0 0"/>
  </joint>

  <joint name="camera_mast_joint" type="fixed">
    <parent link="base_link"/>
    <child link="camera_mast"/>
    <origin xyz="0.09 0 0.11" rpy="0 0 0"/>
  </joint>

  <!-- 0.20 m above the floor, 0.24 m ahead of the wheel axis, looking straight down:
       far enough ahead that the view clears the chassis and the gripper (its rear edge
       at gripper height lies 0.166 m ahead of the axis) -->
  <joint name="camera_joint" type="fixed">
    <parent link="base_link"/>
    <child link="camera_link"/>
    <origin xyz="0.24 0 0.16" rpy="0 1.5707963267948966 0"/>
  </joint>

  <!-- where a carried tag is held: ahead of the chassis, 0.03 m above the floor -->
  <joint name="carry_joint" type="fixed">
    <parent link="base_link"/>
    <child link="carry_point"/>
    <origin xyz="0.15 0 -0.01" rpy="0 0 0"/>
  </joint>
</robot>

<?xml version="1.0"?>
<!-- hookquad: the bundled 12-DoF quadruped of hycol, primitives only, no external files.
     x forward, y left, z up; metres, radians, kilograms.

     Shoulder (the joint-space case): HAA (x) and HFE (y) axes intersect at the hip
     centre. The upper leg carries a ball on that centre which sits in a socket of the
     body (core wall, cradle below, rail behind, each a few millimetres away), and a
     hook tooth on the ball that catches on the rail, the cradle or the core depending
     on how HAA and HFE combine. Body and upper leg are therefore within millimetres
     of each other in every configuration, and their collision surface in (HAA, HFE)
     is not a simple box: Cartesian distance is useless there.

     Legs (the capsule case): 0.16 m thigh and shank on a 0.30 m hip spacing, so front
     and hind, left and right legs can reach and cross each other. -->
<robot name="hookquad">
  <link name="base_link">
    <inertial><mass value="1.4"/><origin xyz="0 0 0"/><inertia ixx="0.006" ixy="0" ixz="0" iyy="0.02" iyz="0" izz="0.025"/></inertial>
    <!-- core: 0.40 x 0.12 x 0.07 -->
    <collision name="core">
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <geometry><box size="0.4 0.12 0.07"/></geometry>
    </collision>
    <!-- side rails between the shoulder sockets -->
    <collision name="rail_left">
      <origin xyz="0 0.0725 0" rpy="0 0 0"/>
      <geometry><box size="0.22 0.025 0.07"/></geometry>
    </collision>
    <collision name="rail_right">
      <origin xyz="0 -0.0725 0" rpy="0 0 0"/>
      <geometry><box size="0.22 0.025 0.07"/></geometry>
    </collision>
    <!-- socket cradles under each hip ball -->
    <collision name="cradle_FL">
      <origin xyz="0.155 0.0725 -0.03" rpy="0 0 0"/>
      <geometry><box size="0.09 0.025 0.01"/></geometry>
    </collision>
    <collision name="cradle_FR">
      <origin xyz="0.155 -0.0725 -0.03" rpy="0 0 0"/>
      <geometry><box size="0.09 0.025 0.01"/></geometry>
    </collision>
    <collision name="cradle_HL">
      <origin xyz="-0.155 0.0725 -0.03" rpy="0 0 0"/>
      <geometry><box size="0.09 0.025 0.01"/></geometry>
    </collision>
    <collision name="cradle_HR">
      <origin xyz="-0.155 -0.0725 -0.03" rpy="0 0 0"/>
      <geometry><box size="0.09 0.025 0.01"/></geometry>
    </collision>
  </link>
  <!-- IMU frame, mounted rotated (rpy in a joint origin) -->
  <link name="imu_link"/>
  <joint name="imu_mount" type="fixed"><parent link="base_link"/><child link="imu_link"/>
    <origin xyz="0.05 0.01 0.036" rpy="0.02 -0.01 1.5707963267948966"/></joint>
  <!-- ===== leg FL ===== -->
  <joint name="FL_HAA" type="revolute">
    <parent link="base_link"/><child link="FL_SHOULDER"/>
    <origin xyz="0.14 0.085 0" rpy="0 0 0"/><axis xyz="1 0 0"/>
    <limit lower="-3.1416" upper="3.1416" effort="2.7" velocity="20"/>
  </joint>
  <link name="FL_SHOULDER">
    <!-- HAA output: a virtual link, the HFE axis meets the HAA axis -->
    <inertial><mass value="0.15"/><origin xyz="0 0 0"/><inertia ixx="0.0001" ixy="0" ixz="0" iyy="0.0001" iyz="0" izz="0.0001"/></inertial>
  </link>
  <joint name="FL_HFE" type="revolute">
    <parent link="FL_SHOULDER"/><child link="FL_UPPER_LEG"/>
    <origin xyz="0 0 0" rpy="0 0 0"/><axis xyz="0 1 0"/>
    <limit lower="-3.1416" upper="3.1416" effort="2.7" velocity="20"/>
  </joint>
  <link name="FL_UPPER_LEG">
    <inertial><mass value="0.15"/><origin xyz="0 0.02 -0.08"/><inertia ixx="0.0004" ixy="0" ixz="0" iyy="0.0004" iyz="0" izz="0.00003"/></inertial>
    <!-- hip ball on the HAA/HFE intersection, 5 mm from the socket walls -->
    <collision name="FL_ball">
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <geometry><sphere radius="0.02"/></geometry>
    </collision>
    <!-- hook tooth on the ball, reaching up and in -->
    <collision name="FL_tooth">
      <origin xyz="0 0.008 0.023" rpy="0 0 0"/>
      <geometry><box size="0.01 0.012 0.022"/></geometry>
    </collision>
    <!-- thigh, outside the body footprint -->
    <collision name="FL_thigh">
      <origin xyz="0 0.045 -0.09" rpy="0 0 0"/>
      <geometry><box size="0.024 0.02 0.16"/></geometry>
    </collision>
  </link>
  <joint name="FL_KFE" type="revolute">
    <parent link="FL_UPPER_LEG"/><child link="FL_LOWER_LEG"/>
    <origin xyz="0 0.065 -0.16" rpy="0 0 0"/><axis xyz="0 1 0"/>
    <limit lower="-3.1416" upper="3.1416" effort="2.7" velocity="20"/>
  </joint>
  <link name="FL_LOWER_LEG">
    <inertial><mass value="0.03"/><origin xyz="0 0 -0.08"/><inertia ixx="0.0001" ixy="0" ixz="0" iyy="0.0001" iyz="0" izz="0.000002"/></inertial>
    <!-- knee drum on the KFE axis, then the shank -->
    <collision name="FL_knee">
      <origin xyz="0 0 0" rpy="1.5707963267948966 0 0"/>
      <geometry><cylinder radius="0.014" length="0.018"/></geometry>
    </collision>
    <collision name="FL_shank">
      <origin xyz="0 0 -0.08" rpy="0 0 0"/>
      <geometry><box size="0.02 0.018 0.16"/></geometry>
    </collision>
  </link>
  <joint name="FL_ANKLE" type="fixed">
    <parent link="FL_LOWER_LEG"/><child link="FL_FOOT"/>
    <origin xyz="0 0 -0.16" rpy="0 0 0"/>
  </joint>
  <link name="FL_FOOT">
    <inertial><mass value="0.007"/><origin xyz="0 0 0"/><inertia ixx="0.000001" ixy="0" ixz="0" iyy="0.000001" iyz="0" izz="0.000001"/></inertial>
    <collision name="FL_sole">
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <geometry><sphere radius="0.018"/></geometry>
    </collision>
  </link>
  <!-- ===== leg FR ===== -->
  <joint name="FR_HAA" type="revolute">
    <parent link="base_link"/><child link="FR_SHOULDER"/>
    <origin xyz="0.14 -0.085 0" rpy="0 0 0"/><axis xyz="1 0 0"/>
    <limit lower="-3.1416" upper="3.1416" effort="2.7" velocity="20"/>
  </joint>
  <link name="FR_SHOULDER">
    <!-- HAA output: a virtual link, the HFE axis meets the HAA axis -->
    <inertial><mass value="0.15"/><origin xyz="0 0 0"/><inertia ixx="0.0001" ixy="0" ixz="0" iyy="0.0001" iyz="0" izz="0.0001"/></inertial>
  </link>
  <joint name="FR_HFE" type="revolute">
    <parent link="FR_SHOULDER"/><child link="FR_UPPER_LEG"/>
    <origin xyz="0 0 0" rpy="0 0 0"/><axis xyz="0 1 0"/>
    <limit lower="-3.1416" upper="3.1416" effort="2.7" velocity="20"/>
  </joint>
  <link name="FR_UPPER_LEG">
    <inertial><mass value="0.15"/><origin xyz="0 0.02 -0.08"/><inertia ixx="0.0004" ixy="0" ixz="0" iyy="0.0004" iyz="0" izz="0.00003"/></inertial>
    <!-- hip ball on the HAA/HFE intersection, 5 mm from the socket walls -->
    <collision name="FR_ball">
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <geometry><sphere radius="0.02"/></geometry>
    </collision>
    <!-- hook tooth on the ball, reaching up and in -->
    <collision name="FR_tooth">
      <origin xyz="0 -0.008 0.023" rpy="0 0 0"/>
      <geometry><box size="0.01 0.012 0.022"/></geometry>
    </collision>
    <!-- thigh, outside the body footprint -->
    <collision name="FR_thigh">
      <origin xyz="0 -0.045 -0.09" rpy="0 0 0"/>
      <geometry><box size="0.024 0.02 0.16"/></geometry>
    </collision>
  </link>
  <joint name="FR_KFE" type="revolute">
    <parent link="FR_UPPER_LEG"/><child link="FR_LOWER_LEG"/>
    <origin xyz="0 -0.065 -0.16" rpy="0 0 0"/><axis xyz="0 1 0"/>
    <limit lower="-3.1416" upper="3.1416" effort="2.7" velocity="20"/>
  </joint>
  <link name="FR_LOWER_LEG">
    <inertial><mass value="0.03"/><origin xyz="0 0 -0.08"/><inertia ixx="0.0001" ixy="0" ixz="0" iyy="0.0001" iyz="0" izz="0.000002"/></inertial>
    <!-- knee drum on the KFE axis, then the shank -->
    <collision name="FR_knee">
      <origin xyz="0 0 0" rpy="1.5707963267948966 0 0"/>
      <geometry><cylinder radius="0.014" length="0.018"/></geometry>
    </collision>
    <collision name="FR_shank">
      <origin xyz="0 0 -0.08" rpy="0 0 0"/>
      <geometry><box size="0.02 0.018 0.16"/></geometry>
    </collision>
  </link>
  <joint name="FR_ANKLE" type="fixed">
    <parent link="FR_LOWER_LEG"/><child link="FR_FOOT"/>
    <origin xyz="0 0 -0.16" rpy="0 0 0"/>
  </joint>
  <link name="FR_FOOT">
    <inertial><mass value="0.007"/><origin xyz="0 0 0"/><inertia ixx="0.000001" ixy="0" ixz="0" iyy="0.000001" iyz="0" izz="0.000001"/></inertial>
    <collision name="FR_sole">
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <geometry><sphere radius="0.018"/></geometry>
    </collision>
  </link>
  <!-- ===== leg HL ===== -->
  <joint name="HL_HAA" type="revolute">
    <parent link="base_link"/><child link="HL_SHOULDER"/>
    <origin xyz="-0.14 0.085 0" rpy="0 0 0"/><axis xyz="1 0 0"/>
    <limit lower="-3.1416" upper="3.1416" effort="2.7" velocity="20"/>
  </joint>
  <link name="HL_SHOULDER">
    <!-- HAA output: a virtual link, the HFE axis meets the HAA axis -->
    <inertial><mass value="0.15"/><origin xyz="0 0 0"/><inertia ixx="0.0001" ixy="0" ixz="0" iyy="0.0001" iyz="0" izz="0.0001"/></inertial>
  </link>
  <joint name="HL_HFE" type="revolute">
    <parent link="HL_SHOULDER"/><child link="HL_UPPER_LEG"/>
    <origin xyz="0 0 0" rpy="0 0 0"/><axis xyz="0 1 0"/>
    <limit lower="-3.1416" upper="3.1416" effort="2.7" velocity="20"/>
  </joint>
  <link name="HL_UPPER_LEG">
    <inertial><mass value="0.15"/><origin xyz="0 0.02 -0.08"/><inertia ixx="0.0004" ixy="0" ixz="0" iyy="0.0004" iyz="0" izz="0.00003"/></inertial>
    <!-- hip ball on the HAA/HFE intersection, 5 mm from the socket walls -->
    <collision name="HL_ball">
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <geometry><sphere radius="0.02"/></geometry>
    </collision>
    <!-- hook tooth on the ball, reaching up and in -->
    <collision name="HL_tooth">
      <origin xyz="0 0.008 0.023" rpy="0 0 0"/>
      <geometry><box size="0.01 0.012 0.022"/></geometry>
    </collision>
    <!-- thigh, outside the body footprint -->
    <collision name="HL_thigh">
      <origin xyz="0 0.045 -0.09" rpy="0 0 0"/>
      <geometry><box size="0.024 0.02 0.16"/></geometry>
    </collision>
  </link>
  <joint name="HL_KFE" type="revolute">
    <parent link="HL_UPPER_LEG"/><child link="HL_LOWER_LEG"/>
    <origin xyz="0 0.065 -0.16" rpy="0 0 0"/><axis xyz="0 1 0"/>
    <limit lower="-3.1416" upper="3.1416" effort="2.7" velocity="20"/>
  </joint>
  <link name="HL_LOWER_LEG">
    <inertial><mass value="0.03"/><origin xyz="0 0 -0.08"/><inertia ixx="0.0001" ixy="0" ixz="0" iyy="0.0001" iyz="0" izz="0.000002"/></inertial>
    <!-- knee drum on the KFE axis, then the shank -->
    <collision name="HL_knee">
      <origin xyz="0 0 0" rpy="1.5707963267948966 0 0"/>
      <geometry><cylinder radius="0.014" length="0.018"/></geometry>
    </collision>
    <collision name="HL_shank">
      <origin xyz="0 0 -0.08" rpy="0 0 0"/>
      <geometry><box size="0.02 0.018 0.16"/></geometry>
    </collision>
  </link>
  <joint name="HL_ANKLE" type="fixed">
    <parent link="HL_LOWER_LEG"/><child link="HL_FOOT"/>
    <origin xyz="0 0 -0.16" rpy="0 0 0"/>
  </joint>
  <link name="HL_FOOT">
    <inertial><mass value="0.007"/><origin xyz="0 0 0"/><inertia ixx="0.000001" ixy="0" ixz="0" iyy="0.000001" iyz="0" izz="0.000001"/></inertial>
    <collision name="HL_sole">
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <geometry><sphere radius="0.018"/></geometry>
    </collision>
  </link>
  <!-- ===== leg HR ===== -->
  <joint name="HR_HAA" type="revolute">
    <parent link="base_link"/><child link="HR_SHOULDER"/>
    <origin xyz="-0.14 -0.085 0" rpy="0 0 0"/><axis xyz="1 0 0"/>
    <limit lower="-3.1416" upper="3.1416" effort="2.7" velocity="20"/>
  </joint>
  <link name="HR_SHOULDER">
    <!-- HAA output: a virtual link, the HFE axis meets the HAA axis -->
    <inertial><mass value="0.15"/><origin xyz="0 0 0"/><inertia ixx="0.0001" ixy="0" ixz="0" iyy="0.0001" iyz="0" izz="0.0001"/></inertial>
  </link>
  <joint name="HR_HFE" type="revolute">
    <parent link="HR_SHOULDER"/><child link="HR_UPPER_LEG"/>
    <origin xyz="0 0 0" rpy="0 0 0"/><axis xyz="0 1 0"/>
    <limit lower="-3.1416" upper="3.1416" effort="2.7" velocity="20"/>
  </joint>
  <link name="HR_UPPER_LEG">
    <inertial><mass value="0.15"/><origin xyz="0 0.02 -0.08"/><inertia ixx="0.0004" ixy="0" ixz="0" iyy="0.0004" iyz="0" izz="0.00003"/></inertial>
    <!-- hip ball on the HAA/HFE intersection, 5 mm from the socket walls -->
    <collision name="HR_ball">
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <geometry><sphere radius="0.02"/></geometry>
    </collision>
    <!-- hook tooth on the ball, reaching up and in -->
    <collision name="HR_tooth">
      <origin xyz="0 -0.008 0.023" rpy="0 0 0"/>
      <geometry><box size="0.01 0.012 0.022"/></geometry>
    </collision>
    <!-- thigh, outside the body footprint -->
    <collision name="HR_thigh">
      <origin xyz="0 -0.045 -0.09" rpy="0 0 0"/>
      <geometry><box size="0.024 0.02 0.16"/></geometry>
    </collision>
  </link>
  <joint name="HR_KFE" type="revolute">
    <parent link="HR_UPPER_LEG"/><child link="HR_LOWER_LEG"/>
    <origin xyz="0 -0.065 -0.16" rpy="0 0 0"/><axis xyz="0 1 0"/>
    <limit lower="-3.1416" upper="3.1416" effort="2.7" velocity="20"/>
  </joint>
  <link name="HR_LOWER_LEG">
    <inertial><mass value="0.03"/><origin xyz="0 0 -0.08"/><inertia ixx="0.0001" ixy="0" ixz="0" iyy="0.0001" iyz="0" izz="0.000002"/></inertial>
    <!-- knee drum on the KFE axis, then the shank -->
    <collision name="HR_knee">
      <origin xyz="0 0 0" rpy="1.5707963267948966 0 0"/>
      <geometry><cylinder radius="0.014" length="0.018"/></geometry>
    </collision>
    <collision name="HR_shank">
      <origin xyz="0 0 -0.08" rpy="0 0 0"/>
      <geometry><box size="0.02 0.018 0.16"/></geometry>
    </collision>
  </link>
  <joint name="HR_ANKLE" type="fixed">
    <parent link="HR_LOWER_LEG"/><child link="HR_FOOT"/>
    <origin xyz="0 0 -0.16" rpy="0 0 0"/>
  </joint>
  <link name="HR_FOOT">
    <inertial><mass value="0.007"/><origin xyz="0 0 0"/><inertia ixx="0.000001" ixy="0" ixz="0" iyy="0.000001" iyz="0" izz="0.000001"/></inertial>
    <collision name="HR_sole">
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <geometry><sphere radius="0.018"/></geometry>
    </collision>
  </link>
</robot>

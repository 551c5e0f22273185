<?xml version="1.0"?>
<!-- The 12-DOF, 1.515 kg biped of Trojnacki & Zielinska (2011), as in docs/model.md.
     Point-mass model: every segment is a point mass at the middle of the length it
     spans (segment 1 at the hip joint, the body at R), so inertias are zero.
     Joint origins and axes are exactly those of the chain in docs/model.md:
     Trans(0, s d0/2, -l1) Rz(th1) Rx(th2) Trans(0,0,-l2) Ry(th3) Trans(0,0,-l3) Ry(th4)
     Trans(0,0,-l4) Ry(th5) Trans(0,0,-l5) [F] Rx(th6) Trans(0,0,-h6) [S].
     Biped roles, the foot spring and the drive limit: trojnacki2011.roles.json. -->
<robot name="trojnacki2011">
  <link name="body">
    <inertial>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <mass value="0.363"/>
      <inertia ixx="0" ixy="0" ixz="0" iyy="0" iyz="0" izz="0"/>
    </inertial>
  </link>
  <link name="L_hip_upper">
    <inertial>
      <origin xyz="0 0 0.0" rpy="0 0 0"/>
      <mass value="0.096"/>
      <inertia ixx="0" ixy="0" ixz="0" iyy="0" iyz="0" izz="0"/>
    </inertial>
  </link>
  <joint name="L_hip_yaw" type="revolute">
    <parent link="body"/>
    <child link="L_hip_upper"/>
    <origin xyz="0 0.031 -0.025" rpy="0 0 0"/>
    <axis xyz="0 0 1"/>
    <limit lower="-0.5" upper="0.5" effort="1.5" velocity="3.490658503988659"/>
  </joint>
  <link name="L_hip_lower">
    <inertial>
      <origin xyz="0 0 -0.0125" rpy="0 0 0"/>
      <mass value="0.013"/>
      <inertia ixx="0" ixy="0" ixz="0" iyy="0" iyz="0" izz="0"/>
    </inertial>
  </link>
  <joint name="L_hip_roll" type="revolute">
    <parent link="L_hip_upper"/>
    <child link="L_hip_lower"/>
    <origin xyz="0 0 0" rpy="0 0 0"/>
    <axis xyz="1 0 0"/>
    <limit lower="-0.5" upper="0.5" effort="1.5" velocity="3.490658503988659"/>
  </joint>
  <link name="L_thigh">
    <inertial>
      <origin xyz="0 0 -0.0525" rpy="0 0 0"/>
      <mass value="0.171"/>
      <inertia ixx="0" ixy="0" ixz="0" iyy="0" iyz="0" izz="0"/>
    </inertial>
  </link>
  <joint name="L_hip_pitch" type="revolute">
    <parent link="L_hip_lower"/>
    <child link="L_thigh"/>
    <origin xyz="0 0 -0.025" rpy="0 0 0"/>
    <axis xyz="0 1 0"/>
    <limit lower="-1.6" upper="1.6" effort="1.5" velocity="3.490658503988659"/>
  </joint>
  <link name="L_shin">
    <inertial>
      <origin xyz="0 0 -0.0525" rpy="0 0 0"/>
      <mass value="0.103"/>
      <inertia ixx="0" ixy="0" ixz="0" iyy="0" iyz="0" izz="0"/>
    </inertial>
  </link>
  <joint name="L_knee" type="revolute">
    <parent link="L_thigh"/>
    <child link="L_shin"/>
    <origin xyz="0 0 -0.105" rpy="0 0 0"/>
    <axis xyz="0 1 0"/>
    <limit lower="-0.1" upper="2.2" effort="1.5" velocity="3.490658503988659"/>
  </joint>
  <link name="L_ankle">
    <inertial>
      <origin xyz="0 0 -0.0125" rpy="0 0 0"/>
      <mass value="0.092"/>
      <inertia ixx="0" ixy="0" ixz="0" iyy="0" iyz="0" izz="0"/>
    </inertial>
  </link>
  <joint name="L_ankle_pitch" type="revolute">
    <parent link="L_shin"/>
    <child link="L_ankle"/>
    <origin xyz="0 0 -0.105" rpy="0 0 0"/>
    <axis xyz="0 1 0"/>
    <limit lower="-1.6" upper="1.6" effort="1.5" velocity="3.490658503988659"/>
  </joint>
  <link name="L_foot">
    <inertial>
      <origin xyz="0 0 -0.0195" rpy="0 0 0"/>
      <mass value="0.101"/>
      <inertia ixx="0" ixy="0" ixz="0" iyy="0" iyz="0" izz="0"/>
    </inertial>
    <!-- sole: 0.100 x 0.060 m, its lower face at -h6 below F -->
    <collision>
      <origin xyz="0 0 -0.037" rpy="0 0 0"/>
      <geometry><box size="0.1 0.06 0.004"/></geometry>
    </collision>
  </link>
  <joint name="L_ankle_roll" type="revolute">
    <parent link="L_ankle"/>
    <child link="L_foot"/>
    <origin xyz="0 0 -0.025" rpy="0 0 0"/>
    <axis xyz="1 0 0"/>
    <limit lower="-0.5" upper="0.5" effort="1.5" velocity="3.490658503988659"/>
  </joint>
  <link name="R_hip_upper">
    <inertial>
      <origin xyz="0 0 0.0" rpy="0 0 0"/>
      <mass value="0.096"/>
      <inertia ixx="0" ixy="0" ixz="0" iyy="0" iyz="0" izz="0"/>
    </inertial>
  </link>
  <joint name="R_hip_yaw" type="revolute">
    <parent link="body"/>
    <child link="R_hip_upper"/>
    <origin xyz="0 -0.031 -0.025" rpy="0 0 0"/>
    <axis xyz="0 0 1"/>
    <limit lower="-0.5" upper="0.5" effort="1.5" velocity="3.490658503988659"/>
  </joint>
  <link name="R_hip_lower">
    <inertial>
      <origin xyz="0 0 -0.0125" rpy="0 0 0"/>
      <mass value="0.013"/>
      <inertia ixx="0" ixy="0" ixz="0" iyy="0" iyz="0" izz="0"/>
    </inertial>
  </link>
  <joint name="R_hip_roll" type="revolute">
    <parent link="R_hip_upper"/>
    <child link="R_hip_lower"/>
    <origin xyz="0 0 0" rpy="0 0 0"/>
    <axis xyz="1 0 0"/>
    <limit lower="-0.5" upper="0.5" effort="1.5" velocity="3.490658503988659"/>
  </joint>
  <link name="R_thigh">
    <inertial>
      <origin xyz="0 0 -0.0525" rpy="0 0 0"/>
      <mass value="0.171"/>
      <inertia ixx="0" ixy="0" ixz="0" iyy="0" iyz="0" izz="0"/>
    </inertial>
  </link>
  <joint name="R_hip_pitch" type="revolute">
    <parent link="R_hip_lower"/>
    <child link="R_thigh"/>
    <origin xyz="0 0 -0.025" rpy="0 0 0"/>
    <axis xyz="0 1 0"/>
    <limit lower="-1.6" upper="1.6" effort="1.5" velocity="3.490658503988659"/>
  </joint>
  <link name="R_shin">
    <inertial>
      <origin xyz="0 0 -0.0525" rpy="0 0 0"/>
      <mass value="0.103"/>
      <inertia ixx="0" ixy="0" ixz="0" iyy="0" iyz="0" izz="0"/>
    </inertial>
  </link>
  <joint name="R_knee" type="revolute">
    <parent link="R_thigh"/>
    <child link="R_shin"/>
    <origin xyz="0 0 -0.105" rpy="0 0 0"/>
    <axis xyz="0 1 0"/>
    <limit lower="-0.1" upper="2.2" effort="1.5" velocity="3.490658503988659"/>
  </joint>
  <link name="R_ankle">
    <inertial>
      <origin xyz="0 0 -0.0125" rpy="0 0 0"/>
      <mass value="0.092"/>
      <inertia ixx="0" ixy="0" ixz="0" iyy="0" iyz="0" izz="0"/>
    </inertial>
  </link>
  <joint name="R_ankle_pitch" type="revolute">
    <parent link="R_shin"/>
    <child link="R_ankle"/>
    <origin xyz="0 0 -0.105" rpy="0 0 0"/>
    <axis xyz="0 1 0"/>
    <limit lower="-1.6" upper="1.6" effort="1.5" velocity="3.490658503988659"/>
  </joint>
  <link name="R_foot">
    <inertial>
      <origin xyz="0 0 -0.0195" rpy="0 0 0"/>
      <mass value="0.101"/>
      <inertia ixx="0" ixy="0" ixz="0" iyy="0" iyz="0" izz="0"/>
    </inertial>
    <!-- sole: 0.100 x 0.060 m, its lower face at -h6 below F -->
    <collision>
      <origin xyz="0 0 -0.037" rpy="0 0 0"/>
      <geometry><box size="0.1 0.06 0.004"/></geometry>
    </collision>
  </link>
  <joint name="R_ankle_roll" type="revolute">
    <parent link="R_ankle"/>
    <child link="R_foot"/>
    <origin xyz="0 0 -0.025" rpy="0 0 0"/>
    <axis xyz="1 0 0"/>
    <limit lower="-0.5" upper="0.5" effort="1.5" velocity="3.490658503988659"/>
  </joint>
</robot>

<?xml version="1.0"?>
<?xml-model href="http://download.ros.org/schema/package_format3.xsd" schematypens="http://www.w3.org/2001/XMLSchema"?>
<package format="3">
  <name>ship_sim</name>
  <version>0.1.0</version>
  <description>
    Rigid ships of any triangulated shape floating, pitching and rolling on a Tessendorf FFT
    ocean (hydrostatic centroid forces, composed leapfrog solver, PID steering), as a ROS 2 node,
    a command-line tool and a Python library.
  </description>
  <maintainer email="ship-sim@example.com">ship_sim developers</maintainer>
  <license>Apache-2.0</license>

  <exec_depend>rclpy</exec_depend>
  <exec_depend>std_msgs</exec_depend>
  <exec_depend>std_srvs</exec_depend>
  <exec_depend>geometry_msgs</exec_depend>
  <exec_depend>nav_msgs</exec_depend>
  <exec_depend>sensor_msgs</exec_depend>
  <exec_depend>visualization_msgs</exec_depend>
  <exec_depend>diagnostic_msgs</exec_depend>
  <exec_depend>rosgraph_msgs</exec_depend>
  <exec_depend>lifecycle_msgs</exec_depend>
  <exec_depend>builtin_interfaces</exec_depend>
  <exec_depend>rcl_interfaces</exec_depend>
  <exec_depend>tf2_msgs</exec_depend>
  <exec_depend>launch</exec_depend>
  <exec_depend>launch_ros</exec_depend>
  <exec_depend>ros2bag</exec_depend>
  <exec_depend>python3-numpy</exec_depend>
  <exec_depend>python3-scipy</exec_depend>
  <exec_depend>python3-yaml</exec_depend>
  <exec_depend>python3-trimesh-pip</exec_depend>
  <exec_depend>python3-networkx</exec_depend>
  <exec_depend>python3-numba</exec_depend>
  <exec_depend>python3-matplotlib</exec_depend>
  <exec_depend>python3-tqdm</exec_depend>
  <exec_depend>python3-rosbags-pip</exec_depend>
  <!-- the builtin hulls' shipped seakeeping databases (hydrodynamics.model linear): xarray
       datasets in NetCDF files; h5netcdf comes from pip (`pip install h5netcdf`). -->
  <exec_depend>python3-xarray</exec_depend>
  <exec_depend>python3-h5py</exec_depend>
  <!-- ship-sim export / render (optional at run time): usd-core, pygltflib and imageio-ffmpeg
       come from pip (`pip install usd-core pygltflib imageio-ffmpeg`). -->
  <exec_depend>python3-imageio</exec_depend>

  <test_depend>ament_flake8</test_depend>
  <test_depend>python3-pytest</test_depend>
  <test_depend>python3-hypothesis</test_depend>
  <test_depend>python3-pytest-timeout</test_depend>
  <!-- test/test_spectra.py cross-checks PM/JONSWAP/TMA against wavespectra, which has no
       rosdep key: `pip install wavespectra` (the setup.py 'test' extra has it). -->
  <test_depend>python3-mcap-pip</test_depend>
  <test_depend>python3-mcap-ros2-support-pip</test_depend>
  <test_depend>domain_coordinator</test_depend>

  <export>
    <build_type>ament_python</build_type>
  </export>
</package>

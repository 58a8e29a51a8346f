"""The ROS 2 adapter: the only subpackage that imports rclpy or message packages (where a module
here does, it says so in its docstring)."""

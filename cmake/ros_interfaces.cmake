# Messages, services and dynamic_reconfigure options (before catkin_package).

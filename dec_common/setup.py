from glob import glob

from setuptools import find_packages, setup

package_name = "dec_common"

setup(
    name=package_name,
    version="0.1.0",
    packages=find_packages(exclude=["test"]),
    data_files=[
        ("share/ament_index/resource_index/packages", ["resource/" + package_name]),
        ("share/" + package_name, ["package.xml"]),
        ("share/" + package_name + "/config", glob("config/*.yaml") + glob("config/*.xml")),
        # sets FASTRTPS_DEFAULT_PROFILES_FILE when install/setup.bash is sourced (listed in colcon.pkg)
        ("share/" + package_name + "/hook", glob("hook/*")),
    ],
    install_requires=["setuptools"],
    zip_safe=True,
    maintainer="pepper-tour maintainers",
    maintainer_email="maintainers@pepper-tour.dev",
    description="Shared base of the pepper-tour nodes: lifecycle node, parameters, topic map, QoS, calls.",
    license="Apache-2.0",
    entry_points={
        "console_scripts": [
            "heartbeat = dec_common.heartbeat_node:main",
        ],
    },
)

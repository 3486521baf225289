from glob import glob

from setuptools import find_packages, setup

package_name = "gesture_execution"

setup(
    name=package_name,
    version="0.1.0",
    packages=find_packages(exclude=["test"]),
    data_files=[
        ("share/ament_index/resource_index/packages", ["resource/" + package_name]),
        ("share/" + package_name, ["package.xml"]),
        ("share/" + package_name + "/config", glob("config/*.yaml")),
        ("share/" + package_name + "/data", glob("data/*.yaml")),
    ],
    install_requires=["setuptools"],
    zip_safe=True,
    maintainer="pepper-tour maintainers",
    maintainer_email="maintainers@pepper-tour.dev",
    description="Named gestures, deictic pointing with inverse kinematics, bows and nods for Pepper.",
    license="Apache-2.0",
    entry_points={"console_scripts": ["gesture_execution = gesture_execution.gesture_execution_node:main",
                                      "gesture_plot = gesture_execution.plot:main"]},
)

from glob import glob

from setuptools import find_packages, setup

package_name = "behavior_controller"

setup(
    name=package_name,
    version="0.1.0",
    packages=find_packages(exclude=["test"]),
    data_files=[
        ("share/ament_index/resource_index/packages", ["resource/" + package_name]),
        ("share/" + package_name, ["package.xml"]),
        ("share/" + package_name + "/config", glob("config/*.yaml")),
    ],
    install_requires=["setuptools"],
    zip_safe=True,
    maintainer="pepper-tour maintainers",
    maintainer_email="maintainers@pepper-tour.dev",
    description="The tour orchestrator: BehaviorTree.CPP v4 missions executed on py_trees, DEC node library, "
                "knowledge bases.",
    license="Apache-2.0",
    entry_points={"console_scripts": ["behavior_controller = behavior_controller.behavior_controller_node:main"]},
)

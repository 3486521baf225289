from glob import glob

from setuptools import find_packages, setup

package_name = "naoqi_bridge"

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
    description="NAOqi bridge: Pepper over libqi, or a simulated Pepper for laptops and CI.",
    license="Apache-2.0",
    entry_points={
        "console_scripts": [
            "naoqi_bridge = naoqi_bridge.naoqi_bridge_node:main",
        ],
    },
)

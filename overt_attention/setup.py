from setuptools import find_packages, setup

package_name = "overt_attention"

setup(
    name=package_name,
    version="0.1.0",
    packages=find_packages(exclude=["test"]),
    data_files=[
        ("share/ament_index/resource_index/packages", ["resource/" + package_name]),
        ("share/" + package_name, ["package.xml"]),
        ("share/" + package_name + "/config", ["config/overt_attention_configuration.yaml"]),
    ],
    install_requires=["setuptools"],
    zip_safe=True,
    maintainer="pepper-tour maintainers",
    maintainer_email="maintainers@pepper-tour.dev",
    description="Overt attention for Pepper: Boolean Map Saliency and attention arbitration (in progress).",
    license="Apache-2.0",
    entry_points={"console_scripts": ["saliency_node = overt_attention.saliency_node:main",
                                      "overt_attention = overt_attention.overt_attention_node:main",
                                      "attention_visualization = overt_attention.attention_visualization:main"]},
)

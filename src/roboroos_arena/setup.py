from setuptools import find_packages, setup

package_name = 'roboroos_arena'

setup(
    name=package_name,
    version='0.1.0',
    packages=find_packages(exclude=['test']),
    data_files=[
        ('share/ament_index/resource_index/packages', ['resource/' + package_name]),
        ('share/' + package_name, ['package.xml']),
    ],
    install_requires=['setuptools'],
    zip_safe=True,
    maintainer='roboroos developers',
    maintainer_email='dev@roboroos.invalid',
    description=('A whole match in simulated time in one process: the same cores as the '
                 'nodes on a simulated clock, deterministic and faster than real time.'),
    license='Apache-2.0',
)
